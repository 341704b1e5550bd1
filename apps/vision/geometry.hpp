// Two-view plane geometry: homography decomposition, two-plane alignment, scale from the
// pose source, ray-plane intersection and the world waypoint (paper eq. 1-6).
//
// Conventions (camera frames, OpenCV axes): X2 = R X1 + T; a plane is N^T X1 = d with unit N
// pointing from camera 1 into the plane (d > 0). The Euclidean homography in normalised image
// coordinates is H = R + T N^T / d (paper: R21 (I - t12 n~1^T), i.e. T = -R21 t12).
#pragma once

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "homography.hpp"
#include "vision_params.hpp"

namespace vision {

struct PlaneMotion {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // camera 1 -> camera 2
  Eigen::Vector3d t_over_d = Eigen::Vector3d::Zero();  // T / d
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();         // unit plane normal in camera 1
};

// Normalises H to unit second singular value with the sign that gives positive depths for
// the given correspondences (normalised coordinates). False if H is degenerate.
bool normalise_homography(const Eigen::Matrix3d& H, const Point2* x1, const Point2* x2, const std::uint8_t* mask,
                          int n, Eigen::Matrix3d& Hn);
// Analytic decomposition (SVD of H^T H, Ma-Soatto-Kosecka-Sastry / Zhang). Writes the
// solutions that put the masked points in front of camera 1 (at most 4, usually 2).
// Returns their count; 0 means degenerate (e.g. no translation).
int decompose_homography(const Eigen::Matrix3d& Hn, const Point2* x1, const std::uint8_t* mask, int n,
                         PlaneMotion out[4]);
// Chooses the solution whose rotation is nearest the pose source's relative rotation and
// (if t_prior is non-zero) whose translation points the same way. -1 if none is within tol.
int choose_solution(const PlaneMotion* sols, int count, const Eigen::Matrix3d& R_prior, const Eigen::Vector3d& t_prior,
                    double max_rot_err_rad, double* rot_err_rad);
double rotation_angle(const Eigen::Matrix3d& R);

// Two planes seen under one camera motion: H_k = R + tau m_k^T with |tau| = 1.
struct TwoPlaneMotion {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d tau = Eigen::Vector3d::UnitX();  // unit translation direction (camera 2 frame)
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero();    // N1 |T| / d1
  Eigen::Vector3d m2 = Eigen::Vector3d::Zero();    // N2 |T| / d2
  double rms_before = 0, rms_after = 0;            // normalised-coordinate residuals
  int iterations = 0;
};

// Joint maximum-likelihood alignment of the two homographies: one R and one translation
// direction, two plane vectors, Levenberg-Marquardt on the transfer errors of both inlier
// sets (this enforces the common epipole the epipolar-constraint alignment relies on).
// Inputs are normalised coordinates. Bounded iterations, no heap. parallel: the second plane
// is constrained parallel to the first (a rooftop above the floor), one parameter instead of 3.
bool align_two_planes(const Point2* x1, const Point2* x2, const std::uint8_t* in_a, const std::uint8_t* in_b, int n,
                      const PlaneMotion& init_a, const Eigen::Matrix3d& Hn_b, bool parallel, TwoPlaneMotion& out);

// Vehicle pose in the world (mocap) frame.
struct VehiclePose {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();  // body-to-world
};

// Mount (R_c camera-to-body, t_c lever arm) from the camera model.
Eigen::Matrix3d mount_rotation(const CameraModel& cam);
Eigen::Vector3d mount_lever(const CameraModel& cam);
// Camera centre in the world: P_V + R_V t_c.
Eigen::Vector3d camera_centre_w(const VehiclePose& v, const CameraModel& cam);
// Relative camera motion the pose source implies (X2 = R X1 + T, metres).
void relative_motion(const VehiclePose& v1, const VehiclePose& v2, const CameraModel& cam, Eigen::Matrix3d& R,
                     Eigen::Vector3d& T_m);
// Paper eq. 3: metric length of the camera translation.
double scale_from_pose(const VehiclePose& v1, const VehiclePose& v2, const CameraModel& cam);

// Plane in camera 2 coordinates: N2^T X = d2.
struct CamPlane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d_m = 1;
};
// Metric plane in camera 2 from the motion and scale s = |T| (eq. 4).
CamPlane plane_in_cam2(const Eigen::Matrix3d& R, const Eigen::Vector3d& tau_unit, const Eigen::Vector3d& m, double s_m);
// Ray through normalised point (x, y) intersected with the plane (eq. 5). False if parallel/behind.
bool ray_plane(const CamPlane& pl, double x, double y, Eigen::Vector3d& X_c);
// Camera-2 point to world (eq. 6).
Eigen::Vector3d cam_to_world(const VehiclePose& v2, const CameraModel& cam, const Eigen::Vector3d& X_c);

// Pixel <-> normalised coordinates with radial distortion k1, k2 (fixed-point undistortion).
Point2 undistort_normalise(const CameraModel& cam, double u, double v);
Point2 project_normalised(const CameraModel& cam, double x, double y);

}  // namespace vision

namespace vision {
// One-parameter search for a plane parallel to plane 1 under the known motion: x2 ~ (R + tau
// alpha m1^T) x1, alpha = d1/d2. Every candidate point proposes alpha (exhaustive, bounded by
// n^2); the alpha with most support within thr wins and is re-fit on its inliers. Points with
// skip[i] != 0 are ignored. Returns the inlier count, writes mask.
int fit_parallel_plane(const Point2* x1, const Point2* x2, const std::uint8_t* skip, int n, const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& tau, const Eigen::Vector3d& m1, double thr, double& alpha,
                       std::uint8_t* mask);
// Same search over alpha in (alpha_min, alpha_max]: alpha < 1 finds a plane farther than plane
// 1 (the floor, when the platform top was the dominant plane of the view).
int fit_parallel_plane(const Point2* x1, const Point2* x2, const std::uint8_t* skip, int n, const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& tau, const Eigen::Vector3d& m1, double thr, double alpha_min,
                       double alpha_max, double& alpha, std::uint8_t* mask);
}  // namespace vision

namespace vision {
// Platform top footprint from its inlier points on the top plane (world x, y).
//
// Why not the centroid or the image box of the features: both follow where the texture
// happened to give features and, in a tilted or off-centre view, the image box of a rotated
// rectangle is set by its corners, where features are rarest. The minimum-area rectangle in
// the plane is set by the top's edges (many points along each), so its centre is the
// platform's centre even when the features are unevenly spread.
struct PlatformFootprint {
  Eigen::Vector2d centre_xy = Eigen::Vector2d::Zero();
  double yaw_rad = 0;       // direction of the rectangle's first side, in [0, pi/2)
  double length_m = 0;      // side along yaw_rad
  double width_m = 0;
  int used = 0;             // points kept after trimming
};
// Points farther from the median point than kFootprintTrim x the 90th percentile of the
// distances are stray matches (floor features passing the plane test): they are dropped.
constexpr double kFootprintTrim = 2.0;
constexpr int kFootprintMinPoints = 6;
constexpr int kFootprintAngleSteps = 90;  // 1 degree: the rectangle's orientation search
// pts: n world points; work: scratch of at least 2 n doubles (taken at start-up by the
// caller). Bounded: O(n log n) trimming + kFootprintAngleSteps x n. False if too few points.
bool platform_footprint(const Eigen::Vector2d* pts, int n, double* work, PlatformFootprint& out);
// The rectangle's corners in world x, y (counter-clockwise from the low-u, low-v corner).
void footprint_corners(const PlatformFootprint& fp, Eigen::Vector2d out[4]);
// World point to camera coordinates of the given pose (inverse of cam_to_world).
Eigen::Vector3d world_to_cam(const VehiclePose& v, const CameraModel& cam, const Eigen::Vector3d& X_w);
}  // namespace vision

namespace vision {
// Reference size of the platform top: a high percentile of the footprint areas of the last
// kRing solves. A footprint much smaller than it covers only part of the top (features tracked
// over only part of it, or a view that cut it) and its centre is not the platform's centre.
// The percentile, not the maximum, so one footprint inflated by stray matches cannot make
// every later one look partial. Fixed storage; bounded.
class FootprintReference {
 public:
  static constexpr int kRing = 16;          // ~1 s of solves: old views age out
  static constexpr double kPercentile = 0.75;
  // Below this fraction of the reference area the footprint is a fragment. Low on purpose:
  // stricter gates (0.75, 0.35) rejected most landing_a solves (its big top is often only
  // partly tracked) and left it 58-80 mm off; 0.2 still rejects landing_c's 6 % fragments
  // (0.07 x 0.05 m of 0.216 x 0.279). Partly tracked tops above it still bias the aim.
  static constexpr double kMinFraction = 0.2;
  void reset() { n_ = 0; head_ = 0; }
  void add(double area_m2);
  double reference_m2() const;  // 0 while empty
  bool complete(double area_m2) const { return n_ == 0 || area_m2 >= kMinFraction * reference_m2(); }
  int count() const { return n_; }

 private:
  double ring_[kRing] = {};
  mutable double scratch_[kRing] = {};
  int n_ = 0, head_ = 0;
};
}  // namespace vision
