#include "contact.hpp"

#include <algorithm>
#include <cmath>

namespace sim {
namespace {

// Above this tangential speed friction is pure Coulomb; below it, viscous (sticks smoothly).
constexpr double kFrictionViscous_nspm = 300.0;
// Body-vs-wall damping: about half critical for the vehicle mass on the wall spring.
constexpr double kBodyDamping_nspm = 40.0;

}  // namespace

const char* to_string(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::kNone: return "none";
    case SurfaceKind::kFloor: return "floor";
    case SurfaceKind::kBoxTop: return "box_top";
    case SurfaceKind::kBoxSide: return "box_side";
    case SurfaceKind::kBoxBottom: return "box_bottom";
  }
  return "?";
}

void ContactModel::configure(const Scenario& sc) {
  spec_ = sc.contact;
  body_radius_m_ = sc.vehicle.body_radius_m;
  const double w = sc.vehicle.gear_half_width_m, h = sc.vehicle.gear_height_m;
  foot_b_ = {Eigen::Vector3d(w, w, -h), Eigen::Vector3d(-w, w, -h), Eigen::Vector3d(-w, -w, -h),
             Eigen::Vector3d(w, -w, -h)};
  for (int i = 0; i < kFeet; ++i) {
    const double ang = M_PI / 4.0 + M_PI / 2.0 * i;  // the vehicle's X rotor layout
    hub_b_[static_cast<std::size_t>(i)] =
        Eigen::Vector3d(sc.vehicle.arm_length_m * std::cos(ang), sc.vehicle.arm_length_m * std::sin(ang), 0.0);
  }
  box_count_ = static_cast<int>(std::min(sc.scene.boxes.size(), kMaxBoxes));
  for (int i = 0; i < box_count_; ++i) {
    const BoxSpec& b = sc.scene.boxes[static_cast<std::size_t>(i)];
    const double yaw = b.yaw_deg * M_PI / 180.0;
    boxes_[i] = Box{Eigen::Vector2d(b.center_xy_m[0], b.center_xy_m[1]), std::cos(yaw), std::sin(yaw), 0.5 * b.size_m[0],
                    0.5 * b.size_m[1], b.base_z_m, b.base_z_m + b.size_m[2]};
  }
  wall_count_ = static_cast<int>(std::min(sc.scene.walls.size(), kMaxWalls));
  for (int i = 0; i < wall_count_; ++i) {
    const WallSpec& ws = sc.scene.walls[static_cast<std::size_t>(i)];
    const double yaw = ws.yaw_deg * M_PI / 180.0;
    Wall& wl = walls_[i];
    wl.c = Eigen::Vector3d(ws.center_xy_m[0], ws.center_xy_m[1], 0.0);
    wl.a = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
    wl.n = Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0.0);
    wl.half_w = 0.5 * ws.width_m;
    wl.z0 = ws.base_z_m;
    wl.z1 = ws.base_z_m + ws.height_m;
    wl.holes = static_cast<int>(std::min(ws.openings.size(), kMaxOpenings));
    for (int k = 0; k < wl.holes; ++k) {
      const OpeningSpec& o = ws.openings[static_cast<std::size_t>(k)];
      wl.hole[k][0] = o.center_m[0] - 0.5 * o.size_m[0];
      wl.hole[k][2] = o.center_m[0] + 0.5 * o.size_m[0];
      wl.hole[k][1] = o.center_m[1] - 0.5 * o.size_m[1];
      wl.hole[k][3] = o.center_m[1] + 0.5 * o.size_m[1];
    }
  }
  for (auto& f : feet_) f = FootContact{};
  body_ = BodyContact{};
  body_was_in_contact_ = false;
  body_was_index_ = -1;
  body_onset_depth_m_ = 0.0;
}

// A foot inside a box is pushed out through the face it penetrates least: from above that is
// the top; a foot that has slid past the edge is no longer inside and simply falls.
bool ContactModel::foot_vs_box(int bi, const Eigen::Vector3d& p, double& depth, Eigen::Vector3d& n,
                               SurfaceKind& kind) const {
  const Box& b = boxes_[bi];
  const double dx = p.x() - b.c.x(), dy = p.y() - b.c.y();
  const double lx = b.cos_yaw * dx + b.sin_yaw * dy, ly = -b.sin_yaw * dx + b.cos_yaw * dy;
  if (std::fabs(lx) >= b.hx || std::fabs(ly) >= b.hy || p.z() <= b.z0 || p.z() >= b.z1) return false;
  const double d_top = b.z1 - p.z(), d_bot = p.z() - b.z0;
  const double d_x = b.hx - std::fabs(lx), d_y = b.hy - std::fabs(ly);
  depth = d_top;
  n = Eigen::Vector3d::UnitZ();
  kind = SurfaceKind::kBoxTop;
  if (d_x < depth) {
    depth = d_x;
    const double s = lx > 0 ? 1.0 : -1.0;
    n = Eigen::Vector3d(s * b.cos_yaw, s * b.sin_yaw, 0.0);
    kind = SurfaceKind::kBoxSide;
  }
  if (d_y < depth) {
    depth = d_y;
    const double s = ly > 0 ? 1.0 : -1.0;
    n = Eigen::Vector3d(-s * b.sin_yaw, s * b.cos_yaw, 0.0);
    kind = SurfaceKind::kBoxSide;
  }
  if (d_bot < depth) {
    depth = d_bot;
    n = -Eigen::Vector3d::UnitZ();
    kind = SurfaceKind::kBoxBottom;
  }
  return true;
}

void ContactModel::foot_force(int i, const Eigen::Vector3d& p, const Eigen::Vector3d& v, Eigen::Vector3d& f) {
  point_force(p, v, feet_[static_cast<std::size_t>(i)], f);
}

void ContactModel::point_force(const Eigen::Vector3d& p, const Eigen::Vector3d& v, FootContact& fc,
                               Eigen::Vector3d& f) const {
  fc = FootContact{};
  fc.position_w = p;
  f.setZero();
  double depth = 0.0;
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  SurfaceKind kind = SurfaceKind::kNone;
  int box = -1;
  if (p.z() < 0.0) {
    depth = -p.z();
    kind = SurfaceKind::kFloor;
  }
  for (int b = 0; b < box_count_; ++b) {
    double d;
    Eigen::Vector3d nb;
    SurfaceKind k;
    if (foot_vs_box(b, p, d, nb, k) && d > depth) {
      depth = d;
      n = nb;
      kind = k;
      box = b;
    }
  }
  if (kind == SurfaceKind::kNone) return;
  const double vn = v.dot(n);
  const double fn = std::max(0.0, spec_.stiffness_n_per_m * depth - spec_.damping_ns_per_m * vn);
  const Eigen::Vector3d vt = v - vn * n;
  const double vt_norm = vt.norm();
  Eigen::Vector3d ft = Eigen::Vector3d::Zero();
  if (vt_norm > 1e-12) {
    const double mag = std::min(spec_.friction * fn, kFrictionViscous_nspm * vt_norm);
    ft = -mag * vt / vt_norm;
  }
  f = fn * n + ft;
  fc.in_contact = fn > 0.0 || depth > 0.0;
  fc.surface = kind;
  fc.box_index = box;
  fc.normal_force_n = fn;
  fc.depth_m = depth;
}

bool ContactModel::closest_on_wall(int wi, const Eigen::Vector3d& p, Eigen::Vector3d& q) const {
  const Wall& w = walls_[wi];
  const Eigen::Vector3d d = p - w.c;
  double s = std::clamp(d.dot(w.a), -w.half_w, w.half_w);
  double z = std::clamp(p.z(), w.z0, w.z1);
  for (int k = 0; k < w.holes; ++k) {
    const double* h = w.hole[k];
    if (s > h[0] && s < h[2] && z > h[1] && z < h[3]) {
      // Inside an opening: the nearest solid point is on the nearest opening edge.
      const double dl = s - h[0], dr = h[2] - s, db = z - h[1], dt = h[3] - z;
      const double m = std::min(std::min(dl, dr), std::min(db, dt));
      if (m == dl) {
        s = h[0];
      } else if (m == dr) {
        s = h[2];
      } else if (m == db) {
        z = h[1];
      } else {
        z = h[3];
      }
      break;
    }
  }
  q = w.c + s * w.a + Eigen::Vector3d(0, 0, z);
  return true;
}

double ContactModel::opening_margin(int wi, const Eigen::Vector3d& p, int& opening) const {
  const Wall& w = walls_[wi];
  const double s = (p - w.c).dot(w.a), z = p.z();
  double best = -1e9;
  opening = -1;
  for (int k = 0; k < w.holes; ++k) {
    const double* h = w.hole[k];
    // Positive inside: distance to the nearest edge; negative outside: minus the distance to the rectangle.
    double m;
    if (s > h[0] && s < h[2] && z > h[1] && z < h[3]) {
      m = std::min(std::min(s - h[0], h[2] - s), std::min(z - h[1], h[3] - z));
    } else {
      const double ex = std::max(std::max(h[0] - s, s - h[2]), 0.0), ez = std::max(std::max(h[1] - z, z - h[3]), 0.0);
      m = -std::hypot(ex, ez);
    }
    if (m > best) {
      best = m;
      opening = k;
    }
  }
  return best;
}

double ContactModel::wall_side(int wi, const Eigen::Vector3d& p) const { return (p - walls_[wi].c).dot(walls_[wi].n); }

void ContactModel::body_force(const Eigen::Vector3d& p, const Eigen::Vector3d& v, Eigen::Vector3d& f) {
  f.setZero();
  body_ = BodyContact{};
  double best = 1e9;
  Eigen::Vector3d q_best = p;
  for (int w = 0; w < wall_count_; ++w) {
    Eigen::Vector3d q;
    closest_on_wall(w, p, q);
    const double d = (p - q).norm();
    if (d < best) {
      best = d;
      q_best = q;
      body_.with_wall = true;
      body_.index = w;
    }
  }
  // Box sides only: the gear, not the body sphere, meets a box top.
  for (int b = 0; b < box_count_; ++b) {
    const Box& bx = boxes_[b];
    const double dx = p.x() - bx.c.x(), dy = p.y() - bx.c.y();
    const double lx = std::clamp(bx.cos_yaw * dx + bx.sin_yaw * dy, -bx.hx, bx.hx);
    const double ly = std::clamp(-bx.sin_yaw * dx + bx.cos_yaw * dy, -bx.hy, bx.hy);
    const double lz = std::clamp(p.z(), bx.z0, bx.z1);
    if (lz >= bx.z1 - 1e-6) continue;  // nearest point on the top face or its edge
    const Eigen::Vector3d q(bx.c.x() + bx.cos_yaw * lx - bx.sin_yaw * ly, bx.c.y() + bx.sin_yaw * lx + bx.cos_yaw * ly, lz);
    const double d = (p - q).norm();
    if (d < best) {
      best = d;
      q_best = q;
      body_.with_wall = false;
      body_.index = b;
    }
  }
  body_.distance_m = best;
  if (best >= body_radius_m_ || best < 1e-9) {
    body_.in_contact = false;
    body_was_in_contact_ = false;
    return;
  }
  const double depth_m = body_radius_m_ - best;
  const bool same_surface =
      body_was_in_contact_ && body_was_with_wall_ == body_.with_wall && body_was_index_ == body_.index;
  body_onset_depth_m_ = same_surface ? std::min(body_onset_depth_m_, depth_m) : depth_m;
  body_was_in_contact_ = true;
  body_was_with_wall_ = body_.with_wall;
  body_was_index_ = body_.index;
  const Eigen::Vector3d n = (p - q_best) / best;
  const double vn = v.dot(n);
  const double k = spec_.wall_stiffness_n_per_m;
  const double fn = std::max(0.0, k * (depth_m - body_onset_depth_m_) - kBodyDamping_nspm * vn);
  f = fn * n;
  body_.in_contact = true;
  body_.force_w = f;
}

void ContactModel::compute(const Eigen::Vector3d& p_w, const Eigen::Matrix3d& R_wb, const Eigen::Vector3d& v_w,
                           const Eigen::Vector3d& w_b, Eigen::Vector3d& f_w, Eigen::Vector3d& tau_b) {
  f_w.setZero();
  tau_b.setZero();
  for (int i = 0; i < kFeet; ++i) {
    const Eigen::Vector3d& r = foot_b_[static_cast<std::size_t>(i)];
    const Eigen::Vector3d p = p_w + R_wb * r;
    const Eigen::Vector3d v = v_w + R_wb * w_b.cross(r);
    Eigen::Vector3d f;
    foot_force(i, p, v, f);
    f_w += f;
    tau_b += r.cross(R_wb.transpose() * f);
    const Eigen::Vector3d& rh = hub_b_[static_cast<std::size_t>(i)];
    const Eigen::Vector3d ph = p_w + R_wb * rh;
    const Eigen::Vector3d vh = v_w + R_wb * w_b.cross(rh);
    FootContact hub;  // not kept: reports and touchdown truth are about the gear
    point_force(ph, vh, hub, f);
    f_w += f;
    tau_b += rh.cross(R_wb.transpose() * f);
  }
  Eigen::Vector3d fb;
  body_force(p_w, v_w, fb);
  f_w += fb;
}

}  // namespace sim
