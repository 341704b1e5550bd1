// Camera renderer: draws the scenario's textured planes (floor, box faces, walls with openings,
// whatever lies behind them) as seen by the calibrated camera from a pose.
//
// Method: for every pixel the undistorted viewing ray is precomputed at init. Each frame, every
// visible planar rectangle is transformed into the camera frame and its projected bounding box
// marks the 16 x 16 pixel tiles it may cover; each pixel then intersects only its tile's
// candidates and keeps the nearest hit (correct occlusion). The hit is shaded with a trilinear
// mip-mapped texture lookup whose level comes from the pixel's footprint on that plane (area
// averaging), a fixed Lambert shade per face, the exposure gain and seeded read noise. Pixels
// on a boundary between surfaces are 2 x 2 supersampled so edges are anti-aliased (sub-pixel
// accurate edges and corners). All buffers are allocated in init(); render() never allocates.
//
// Two threads: both passes work on rows of tiles that the calling thread and one helper thread
// (started in init()) claim one at a time from a shared counter. Every pixel is computed by
// the same code from the same inputs whichever thread takes its row, so the frame is bit for
// bit the same with one thread or two. The caller works too, so a helper the OS never
// schedules costs only its share of speed; a helper preempted inside a row makes the caller
// wait for that row (on an oversubscribed machine two threads can be as slow as one).
//
// Not thread-safe: one Renderer per calling thread (render() uses internal scratch buffers).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "camera_model.hpp"
#include "scenario.hpp"
#include "texture.hpp"

namespace sim {

// One textured rectangle of the scene, in world coordinates. Points are p0 + u*eu + v*ev with
// u in [0, width_m], v in [0, height_m]; holes are rectangles in the same (u, v) metres.
struct ScenePlane {
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d eu = Eigen::Vector3d::UnitX();
  Eigen::Vector3d ev = Eigen::Vector3d::UnitY();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  // eu x ev; the visible side for one-sided planes
  double width_m = 1.0;
  double height_m = 1.0;
  bool two_sided = false;
  int texture = 0;
  float shade = 1.0f;
  int hole_count = 0;
  double holes[kMaxOpenings][4] = {};  // u0, v0, u1, v1
  enum class Owner : std::uint8_t { kFloor, kBox, kWall } owner = Owner::kFloor;
  int owner_index = 0;
};

// Builds the plane list of a scene (shared by the renderer and by tests/tools).
void build_scene_planes(const Scenario& sc, std::vector<ScenePlane>& planes);

class Renderer {
 public:
  static constexpr int kTile = 16;
  static constexpr int kMaxPlanes = 64;

  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Validates the scenario, builds textures and the per-pixel ray table. Start-up only.
  bool init(const Scenario& sc, std::string* err);
  bool ready() const { return ready_; }

  const CameraModel& camera() const { return cam_; }
  int width() const { return cam_.width_px(); }
  int height() const { return cam_.height_px(); }
  std::size_t frame_bytes() const { return static_cast<std::size_t>(width()) * static_cast<std::size_t>(height()); }
  const std::vector<ScenePlane>& planes() const { return planes_; }

  // Render from the vehicle body pose (body-to-world rotation, CoM position); the mount applies.
  // exposure_us scales brightness relative to the scenario's nominal exposure; frame_index
  // selects the noise pattern (same index, same noise). False if not ready or out is too small.
  bool render_body(const Eigen::Matrix3d& R_wb, const Eigen::Vector3d& p_wb, double exposure_us,
                   std::uint32_t frame_index, std::uint8_t* out, std::size_t capacity);
  // Render from a camera pose directly (camera-to-world rotation, camera centre).
  bool render_camera(const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& C_w, double exposure_us,
                     std::uint32_t frame_index, std::uint8_t* out, std::size_t capacity);

  // Noise off/on (tests that measure geometry switch it off).
  void set_noise_enabled(bool on) { noise_enabled_ = on; }

  // 1 = render on the calling thread only; 2 (default) = with the helper thread. The helper is
  // started on the first init() that wants it; if the OS refuses a thread the renderer runs
  // on one. Output does not depend on this setting.
  void set_threads(int n) { threads_wanted_ = n <= 1 ? 1 : 2; }
  int threads() const;

 private:
  struct FramePlane;
  struct Helper;
  enum class Pass : std::uint8_t { kVisibility, kShade };
  struct PassArgs {
    Pass pass = Pass::kVisibility;
    std::uint8_t* out = nullptr;
    float bg = 0.0f;
    const float* noise = nullptr;
  };
  bool start_helper();
  void run_pass(const PassArgs& a);
  void work_rows(const PassArgs& a, std::uint32_t gen);
  void helper_main();
  void prepare_planes(const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& C_w, float gain);
  void mark_tiles(int slot, const ScenePlane& p, const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& C_w);
  int tile_candidates(int tx, int ty, int* cand) const;
  void visibility_tile(int tx, int ty);
  bool tile_covered_by(int slot, const int* cand, int n, int tx, int ty) const;
  void shade_tile(int tx, int ty, std::uint8_t* out, float bg, const float* noise);
  void shade_run(const FramePlane& f, int y, int xa, int xb, std::uint8_t* __restrict out,
                 const float* __restrict noise) const;
  float shade_edge_pixel(float rx, float ry, const int* cand, int n_cand, float bg) const;

  bool ready_ = false;
  bool noise_enabled_ = true;
  Scenario sc_;
  CameraModel cam_;
  std::vector<ScenePlane> planes_;
  std::vector<Texture> textures_;
  std::vector<float> ray_x_, ray_y_;       // undistorted normalised coordinates per pixel
  std::vector<float> tile_box_;            // per tile: xmin, xmax, ymin, ymax (normalised)
  std::vector<std::uint64_t> tile_mask_;   // per tile: candidate planes this frame
  std::vector<float> noise_table_;         // Gaussian samples, DN
  std::vector<std::uint8_t> tile_uniform_;  // per tile: 1 if wholly inside one plane this frame
  std::vector<std::int8_t> ids_;           // per pixel: nearest plane slot at the centre, -1 none
  std::unique_ptr<FramePlane[]> frame_planes_;
  int frame_plane_count_ = 0;
  int tiles_x_ = 0, tiles_y_ = 0;
  float sub_dx_ = 0.0f, sub_dy_ = 0.0f;    // quarter-pixel offsets in normalised units
  int threads_wanted_ = 2;
  std::unique_ptr<Helper> helper_;
};

}  // namespace sim
