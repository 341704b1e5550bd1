// Homography decomposition (paper eq. 1-2): a plane's homography between two views, normalised
// and split into the camera motion and the plane normal, the solution chosen by the pose source.
//
//
// Conventions (camera frames, OpenCV axes): X2 = R X1 + T; a plane is N^T X1 = d with unit N
// pointing from camera 1 into the plane (d > 0). The Euclidean homography in normalised image
// coordinates is H = R + T N^T / d (paper: R21 (I - t12 n~1^T), i.e. T = -R21 t12).
#pragma once

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "homography.hpp"

namespace vision {

// (x, y) -> (x, y, 1).
inline Eigen::Vector3d homogeneous(const Point2& p) { return Eigen::Vector3d(p.x, p.y, 1.0); }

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

}  // namespace vision
