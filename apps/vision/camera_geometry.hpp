// Camera and world geometry (paper eq. 3-6): the vehicle pose, the camera mount, the relative
// motion and metric scale the pose source gives, metric planes in the current camera,
// ray-plane intersection, camera <-> world points and pixel <-> normalised coordinates.
// Conventions: plane_motion.hpp.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "homography.hpp"
#include "vision_params.hpp"

namespace vision {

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

// World point to camera coordinates of the given pose (inverse of cam_to_world).
Eigen::Vector3d world_to_cam(const VehiclePose& v, const CameraModel& cam, const Eigen::Vector3d& X_w);

// Pinhole intrinsics K = [fx 0 cx; 0 fy cy; 0 0 1] (pixels from normalised coordinates).
Eigen::Matrix3d camera_matrix(const CameraModel& cam);
// Pixel <-> normalised coordinates with radial distortion k1, k2 (fixed-point undistortion).
Point2 undistort_normalise(const CameraModel& cam, double u, double v);
Point2 project_normalised(const CameraModel& cam, double x, double y);

}  // namespace vision
