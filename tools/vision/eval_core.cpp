#include "eval_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vision::synth {

PlatformSpec platform_for(const std::string& name) {
  PlatformSpec s;
  s.name = name;
  if (name.find("landing_b") != std::string::npos) { s.sx_m = 0.432; s.sy_m = 0.279; s.height_m = 0.219; }
  else if (name.find("landing_c") != std::string::npos) { s.sx_m = 0.216; s.sy_m = 0.279; s.height_m = 0.219; }
  else { s.sx_m = 0.432; s.sy_m = 0.279; s.height_m = 0.109; }
  return s;
}

CameraModel eval_camera() {
  CameraModel c;
  c.width = 640; c.height = 480; c.fx = 420; c.fy = 420; c.cx = 319.5; c.cy = 239.5;
  set_down_mount(c, 0.0, 0.0, -0.05);
  return c;
}

PairGenerator::PairGenerator(const PlatformSpec& s, unsigned seed)
    : spec(s), cam(eval_camera()), scene(landing_scene(s.cx_m, s.cy_m, s.sx_m, s.sy_m, s.height_m)), rng(seed) {}

namespace {
Eigen::Quaterniond ypr(double yaw, double pitch, double roll) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}
}  // namespace

RenderedPair PairGenerator::next() {
  std::uniform_real_distribution<double> U(-1.0, 1.0), A(1.0, 2.0), B(0.15, 0.45), Ph(0.0, 2 * M_PI);
  std::normal_distribution<double> N(0.0, 1.0);
  RenderedPair p;
  const double yaw = U(rng) * M_PI;
  const double r1 = 0.35 * std::fabs(U(rng)), a1 = Ph(rng);
  p.pose1.p_w = Eigen::Vector3d(spec.cx_m + r1 * std::cos(a1), spec.cy_m + r1 * std::sin(a1), A(rng));
  p.pose1.q_wb = ypr(yaw, 0.05 * U(rng), 0.05 * U(rng));
  const double b = B(rng), ab = Ph(rng);
  p.pose2.p_w = p.pose1.p_w + Eigen::Vector3d(b * std::cos(ab), b * std::sin(ab), 0.15 * U(rng));
  p.pose2.p_w.z() = std::clamp(p.pose2.p_w.z(), 1.0, 2.0);
  p.pose2.q_wb = ypr(yaw + 0.08 * U(rng), 0.05 * U(rng), 0.05 * U(rng));
  auto noisy = [&](const VehiclePose& v) {
    VehiclePose m = v;
    m.p_w += pose_noise_m * Eigen::Vector3d(N(rng), N(rng), N(rng));
    const Eigen::Vector3d w = pose_noise_rad * Eigen::Vector3d(N(rng), N(rng), N(rng));
    m.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? w.normalized() : Eigen::Vector3d::UnitZ())) * v.q_wb;
    return m;
  };
  p.meas1 = noisy(p.pose1);
  p.meas2 = noisy(p.pose2);
  if (render_fn) {
    p.img1 = render_fn(p.pose1, frame_counter++);
    p.img2 = render_fn(p.pose2, frame_counter++);
    return p;
  }
  RenderOptions o;
  o.noise_sigma = img_noise;
  o.seed = static_cast<unsigned>(rng());
  p.img1 = render(scene, cam, p.pose1, o);
  o.seed = static_cast<unsigned>(rng());
  o.gain = 0.9 + 0.2 * (0.5 + 0.5 * U(rng));
  p.img2 = render(scene, cam, p.pose2, o);
  return p;
}

bool add_result(const VisionResult& r, const RenderedPair& p, const CameraModel& cam, double h, ErrStats& st) {
  st.pairs++;
  if (!r.valid) {
    st.reject_counts[static_cast<int>(r.reason)] += 1;
    return false;
  }
  // True camera 2: ray through the aim pixel, intersected with z = h.
  const Point2 q = undistort_normalise(cam, r.aim_px.x(), r.aim_px.y());
  const Eigen::Matrix3d Rwc = p.pose2.q_wb.toRotationMatrix() * mount_rotation(cam);
  const Eigen::Vector3d C = camera_centre_w(p.pose2, cam);
  const Eigen::Vector3d d = Rwc * Eigen::Vector3d(q.x, q.y, 1.0);
  if (std::fabs(d.z()) < 1e-9) return false;
  const double t = (h - C.z()) / d.z();
  const Eigen::Vector3d truth = C + t * d;
  st.valid++;
  st.lateral.push_back((r.waypoint_w.head<2>() - truth.head<2>()).norm());
  st.vertical.push_back(std::fabs(r.waypoint_w.z() - truth.z()));
  st.height.push_back(std::fabs(r.platform_height_m - h));
  st.centre_offset.push_back((r.waypoint_w.head<2>() - st.centre_xy).norm());
  return true;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::string stats_json(const ErrStats& st) {
  char buf[2048];
  const double mx_l = st.lateral.empty() ? -1 : *std::max_element(st.lateral.begin(), st.lateral.end());
  const double mx_v = st.vertical.empty() ? -1 : *std::max_element(st.vertical.begin(), st.vertical.end());
  std::snprintf(buf, sizeof buf,
                "{\"lateral_err_m\": {\"p50\": %.5f, \"p95\": %.5f, \"max\": %.5f}, "
                "\"vertical_err_m\": {\"p50\": %.5f, \"p95\": %.5f, \"max\": %.5f}, "
                "\"height_err_m\": {\"p50\": %.5f, \"p95\": %.5f}, \"waypoint_fraction\": %.4f, \"valid\": %d, "
                "\"pairs\": %d, \"centre_offset_m\": {\"p50\": %.4f, \"p95\": %.4f}, \"rejects\": {",
                percentile(st.lateral, 0.5), percentile(st.lateral, 0.95), mx_l, percentile(st.vertical, 0.5),
                percentile(st.vertical, 0.95), mx_v, percentile(st.height, 0.5), percentile(st.height, 0.95),
                st.pairs ? static_cast<double>(st.valid) / st.pairs : 0.0, st.valid, st.pairs,
                percentile(st.centre_offset, 0.5), percentile(st.centre_offset, 0.95));
  std::string s = buf;
  bool first = true;
  for (int i = 1; i < kRejectCount; ++i) {
    if (st.reject_counts[i] == 0) continue;
    std::snprintf(buf, sizeof buf, "%s\"%s\": %d", first ? "" : ", ", to_string(static_cast<Reject>(i)),
                  static_cast<int>(st.reject_counts[i]));
    s += buf;
    first = false;
  }
  s += "}}";
  return s;
}

}  // namespace vision::synth
