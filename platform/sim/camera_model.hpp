// Calibrated pinhole camera with optional radial distortion and its mount on the vehicle.
// Frames per docs/conventions.md: camera x right, y down, z along the optical axis; R_cb maps
// camera-frame vectors into the body frame (FLU); t_cb is the camera centre in the body frame.
#pragma once

#include <Eigen/Dense>

#include "scenario.hpp"

namespace sim {

class CameraModel {
 public:
  CameraModel() = default;
  static CameraModel from_spec(const CameraSpec& spec);

  int width_px() const { return width_; }
  int height_px() const { return height_; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  double k1() const { return k1_; }
  double k2() const { return k2_; }
  const Eigen::Matrix3d& R_cb() const { return R_cb_; }
  const Eigen::Vector3d& t_cb() const { return t_cb_; }
  Eigen::Matrix3d K() const;

  // Camera pose in the world from the vehicle body pose (body-to-world rotation, CoM position).
  void camera_pose(const Eigen::Matrix3d& R_wb, const Eigen::Vector3d& p_wb, Eigen::Matrix3d& R_wc,
                   Eigen::Vector3d& C_w) const;

  // Projects a camera-frame point to pixels (distortion applied). False if behind the camera.
  bool project_cam(const Eigen::Vector3d& p_c, Eigen::Vector2d& px) const;
  // Projects a world point seen from a camera pose.
  bool project_world(const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& C_w, const Eigen::Vector3d& p_w,
                     Eigen::Vector2d& px) const;
  // Undistorted normalised image coordinates (x/z, y/z) of a pixel (fixed-iteration inversion).
  Eigen::Vector2d pixel_to_normalized(double u, double v) const;
  // Applies the radial distortion to normalised coordinates.
  Eigen::Vector2d distort(const Eigen::Vector2d& xn) const;

  static Eigen::Matrix3d down_mount();     // R_cb of the down camera
  static Eigen::Matrix3d forward_mount();  // R_cb of the forward camera

 private:
  int width_ = 640;
  int height_ = 480;
  double fx_ = 667.0, fy_ = 667.0, cx_ = 319.5, cy_ = 239.5, k1_ = 0.0, k2_ = 0.0;
  Eigen::Matrix3d R_cb_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_cb_ = Eigen::Vector3d::Zero();
};

// Body-to-world rotation from ZYX Euler angles (yaw, then pitch, then roll), radians.
Eigen::Matrix3d rotation_from_euler_zyx(double roll_rad, double pitch_rad, double yaw_rad);

}  // namespace sim
