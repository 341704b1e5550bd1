// Landing solve (paper section 3.2): from a pair whose dominant plane is the floor, the
// platform top as a second plane (parallel to the floor, or fitted on its own), one camera
// motion for both, the aim point at the centre of the top's footprint and the waypoint on the
// top in the world. Rejects tops that are only partly in view. No bus inside; buffers taken
// in init().
#pragma once

#include <vector>

#include <Eigen/Core>

#include "camera_geometry.hpp"
#include "footprint.hpp"
#include "plane_fit.hpp"
#include "tracking.hpp"
#include "vision_params.hpp"
#include "vision_result.hpp"

namespace vision {

class LandingSolver {
 public:
  bool init(const VisionParams& p);
  // Forgets the footprint reference (a new approach).
  void reset() { footprint_ref_.reset(); }
  // c holds the pair's correspondences with plane 1 fitted (and plane 2 when c.h2_valid).
  // align: one motion for both planes (align_two_planes); otherwise each decomposed alone.
  // Fills r's waypoint, height, yaw and quality; false with r.reason.
  bool solve(const TrackedFrame& ref, const TrackedFrame& cur, bool align, const PlaneFitter& fit,
             Correspondences& c, VisionResult& r);
  // The top footprint of the last solve that reached the aim point (evaluation).
  const PlatformFootprint& last_footprint() const { return last_footprint_; }

 private:
  // The floor and the platform top as metric planes of the current camera.
  bool planes_in_cam2(const TrackedFrame& ref, const TrackedFrame& cur, bool align, const PlaneFitter& fit,
                      Correspondences& c, VisionResult& r, CamPlane& floor_c, CamPlane& plat_c);
  // The aim ray (normalised ax, ay in the current camera) and r.aim_px: the top's features'
  // centroid, or with landing.aim_box_centre the centre of its footprint, which must be
  // whole and inside both frames (kWhole). kPartial: the top reaches a border or its footprint
  // is incomplete; ax, ay is then the centroid of the part in view (a sighting).
  enum class Aim : std::uint8_t { kNone, kPartial, kWhole };
  Aim aim_ray(const TrackedFrame& ref, const TrackedFrame& cur, const CamPlane& plat_c, Correspondences& c,
               VisionResult& r, double& ax, double& ay);
  // Parallel model: when no plane nearer than the dominant one has support, the dominant
  // plane may be the top. Finds a farther parallel plane with floor support and swaps the
  // roles (c.in1 floor, c.in2 top, floor_m and alpha rewritten). Returns the top's inlier
  // count, 0 if there is no such floor (masks then unchanged apart from c.in2).
  int swap_if_top_dominant(Correspondences& c, PlaneMotion& floor_m, double& alpha, VisionResult& r) const;
  static constexpr double kMinFloorAlpha = 0.2;  // floor at most 5x the top's depth
  // Aim point: the top's footprint in the plane (footprint.hpp platform_footprint).
  bool aim_at_footprint(const TrackedFrame& cur, const CamPlane& plat_c, const Correspondences& c, double& ax,
                        double& ay);
  // The footprint rectangle's corners, projected into both frames of the pair, lie at least
  // the edge margin inside the detector border. A top cut by either frame's border ends where
  // the tracked features end, which is rarely within a few pixels of the border: the feature
  // extent test alone lets cut footprints through, with the aim point pulled off the top's
  // centre toward the part in view.
  bool footprint_in_view(const TrackedFrame& ref, const TrackedFrame& cur) const;

  VisionParams p_;
  double last_footprint_z_m_ = 0;         // world height of the footprint's points (mean)
  std::vector<Eigen::Vector2d> plat_xy_;  // world xy of the platform inliers (start-up sized)
  std::vector<double> plat_work_;
  PlatformFootprint last_footprint_;
  FootprintReference footprint_ref_;
};

}  // namespace vision
