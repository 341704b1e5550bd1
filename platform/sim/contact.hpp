// Contact of the landing gear (four feet) and the vehicle body with the scene: floor, every
// box (top, sides, edges) and walls with openings. Spring-damper normal force with Coulomb
// friction (viscously regularised, so it is smooth and deterministic at a fixed step).
//
// Plain class: no bus. World calls it every physics sub-step.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Dense>

#include "scenario.hpp"

namespace sim {

enum class SurfaceKind : std::uint8_t { kNone = 0, kFloor, kBoxTop, kBoxSide, kBoxBottom };
const char* to_string(SurfaceKind k);

struct FootContact {
  bool in_contact = false;
  SurfaceKind surface = SurfaceKind::kNone;
  int box_index = -1;                     // for box surfaces
  double normal_force_n = 0.0;
  double depth_m = 0.0;
  Eigen::Vector3d position_w = Eigen::Vector3d::Zero();
};

// The body (rotor tips) as a sphere against walls and box sides.
struct BodyContact {
  bool in_contact = false;
  bool with_wall = false;
  int index = -1;            // wall or box index
  double distance_m = 0.0;   // from the centre to the nearest solid point
  Eigen::Vector3d force_w = Eigen::Vector3d::Zero();
};

class ContactModel {
 public:
  static constexpr int kFeet = 4;

  void configure(const Scenario& sc);

  // Forces on the vehicle from the scene at the given state: total force (world) and torque
  // about the centre of mass (body). Fills per-foot and body contact records.
  void compute(const Eigen::Vector3d& p_w, const Eigen::Matrix3d& R_wb, const Eigen::Vector3d& v_w,
               const Eigen::Vector3d& w_b, Eigen::Vector3d& f_w, Eigen::Vector3d& tau_b);

  const FootContact& foot(int i) const { return feet_[static_cast<std::size_t>(i)]; }
  const BodyContact& body() const { return body_; }
  Eigen::Vector3d foot_position_b(int i) const { return foot_b_[static_cast<std::size_t>(i)]; }

  // Closest point of a wall's solid part (its rectangle minus openings) to p; false if none.
  bool closest_on_wall(int wall, const Eigen::Vector3d& p, Eigen::Vector3d& q) const;
  // Distance in the wall plane from p's projection to the nearest opening edge (positive
  // inside an opening, negative outside every opening), and that opening's index.
  double opening_margin(int wall, const Eigen::Vector3d& p, int& opening) const;
  // Signed distance of p from the wall plane along the wall normal (-sin yaw, cos yaw, 0).
  double wall_side(int wall, const Eigen::Vector3d& p) const;

 private:
  bool foot_vs_box(int b, const Eigen::Vector3d& p, double& depth, Eigen::Vector3d& n, SurfaceKind& kind) const;
  void foot_force(int i, const Eigen::Vector3d& p_w, const Eigen::Vector3d& v_w, Eigen::Vector3d& f);
  // One contact point (a foot, or a rotor hub of an upset vehicle) against the floor and boxes.
  void point_force(const Eigen::Vector3d& p_w, const Eigen::Vector3d& v_w, FootContact& fc, Eigen::Vector3d& f) const;
  void body_force(const Eigen::Vector3d& p_w, const Eigen::Vector3d& v_w, Eigen::Vector3d& f);

  struct Box {
    Eigen::Vector2d c;
    double cos_yaw, sin_yaw, hx, hy, z0, z1;
  };
  struct Wall {
    Eigen::Vector3d c;   // centre at base height
    Eigen::Vector3d a;   // horizontal axis
    Eigen::Vector3d n;   // normal
    double half_w, z0, z1;
    int holes;
    double hole[kMaxOpenings][4];  // s0, z0, s1, z1 (s along a from the centre)
  };
  ContactSpec spec_;
  double body_radius_m_ = 0.25;
  std::array<Eigen::Vector3d, kFeet> foot_b_;
  std::array<FootContact, kFeet> feet_;
  // Rotor hubs are contact points like the feet: the sphere below ignores the floor and box
  // tops, so without them a vehicle tipped off an edge or inverted sank through the floor. An
  // upright vehicle's hubs sit a gear height above its feet and touch only what the arms hit.
  std::array<Eigen::Vector3d, kFeet> hub_b_;
  BodyContact body_;
  // Body-sphere penetration counts from the least depth seen since this contact began, so a
  // contact that starts deep stores no energy. It starts deep beside a box: the sphere (rotor
  // tips, larger than the gear) ignores box tops, so its centre crossing the top-face plane
  // meets the side at once, up to a radius deep. Without this a vehicle tipping off an edge was
  // thrown metres sideways.
  bool body_was_in_contact_ = false;
  bool body_was_with_wall_ = false;
  int body_was_index_ = -1;
  double body_onset_depth_m_ = 0.0;
  Box boxes_[kMaxBoxes];
  int box_count_ = 0;
  Wall walls_[kMaxWalls];
  int wall_count_ = 0;
};

}  // namespace sim
