// Scenario loading (toml++) and validation. Every failure names the key and the rule.
#include "scenario.hpp"

#include <cmath>
#include <exception>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

namespace sim {
namespace {

// Reads keys of one TOML table, remembering which were used so that leftovers (typos,
// unsupported options) are reported as unknown keys rather than silently ignored.
class Reader {
 public:
  Reader(const toml::table* t, std::string prefix, ScenarioError& err)
      : t_(t), prefix_(std::move(prefix)), err_(err) {}

  std::string key_name(const std::string& k) const { return prefix_.empty() ? k : prefix_ + "." + k; }
  bool ok() const { return err_.ok; }
  void fail(const std::string& key, const std::string& msg) {
    if (err_.ok) {
      err_.ok = false;
      err_.key = key_name(key);
      err_.message = msg;
    }
  }
  const toml::node* get(const char* key) {
    if (t_ == nullptr || !err_.ok) return nullptr;
    used_.insert(key);
    return t_->get(key);
  }
  void num(const char* key, double& out) {
    const toml::node* n = get(key);
    if (n == nullptr) return;
    if (auto v = n->value<double>()) {
      out = *v;
      if (!std::isfinite(out)) fail(key, "must be a finite number");
    } else {
      fail(key, "must be a number");
    }
  }
  void integer(const char* key, int& out) {
    const toml::node* n = get(key);
    if (n == nullptr) return;
    if (n->is_integer()) {
      const std::int64_t v = n->as_integer()->get();
      if (v < -1000000000LL || v > 1000000000LL) {
        fail(key, "integer out of range");
      } else {
        out = static_cast<int>(v);
      }
    } else {
      fail(key, "must be an integer");
    }
  }
  void u64(const char* key, std::uint64_t& out) {
    const toml::node* n = get(key);
    if (n == nullptr) return;
    if (n->is_integer() && n->as_integer()->get() >= 0) {
      out = static_cast<std::uint64_t>(n->as_integer()->get());
    } else {
      fail(key, "must be a non-negative integer");
    }
  }
  void u32(const char* key, std::uint32_t& out) {
    std::uint64_t v = out;
    u64(key, v);
    if (ok() && v > 0xFFFFFFFFULL) fail(key, "must fit in 32 bits");
    out = static_cast<std::uint32_t>(v);
  }
  void boolean(const char* key, bool& out) {
    const toml::node* n = get(key);
    if (n == nullptr) return;
    if (auto v = n->value<bool>()) {
      out = *v;
    } else {
      fail(key, "must be true or false");
    }
  }
  void str(const char* key, std::string& out) {
    const toml::node* n = get(key);
    if (n == nullptr) return;
    if (auto v = n->value<std::string>()) {
      out = *v;
    } else {
      fail(key, "must be a string");
    }
  }
  template <std::size_t N>
  void arr(const char* key, std::array<double, N>& out) {
    const toml::node* n = get(key);
    if (n == nullptr) return;
    const toml::array* a = n->as_array();
    if (a == nullptr || a->size() != N) {
      fail(key, "must be an array of " + std::to_string(N) + " numbers");
      return;
    }
    for (std::size_t i = 0; i < N; ++i) {
      auto v = (*a)[i].value<double>();
      if (!v || !std::isfinite(*v)) {
        fail(key, "element " + std::to_string(i) + " must be a finite number");
        return;
      }
      out[i] = *v;
    }
  }
  const toml::table* table(const char* key) {
    const toml::node* n = get(key);
    if (n == nullptr) return nullptr;
    if (!n->is_table()) {
      fail(key, "must be a table");
      return nullptr;
    }
    return n->as_table();
  }
  const toml::array* array_of_tables(const char* key) {
    const toml::node* n = get(key);
    if (n == nullptr) return nullptr;
    const toml::array* a = n->as_array();
    if (a == nullptr || !a->is_array_of_tables()) {
      fail(key, "must be an array of tables ([[" + key_name(key) + "]])");
      return nullptr;
    }
    return a;
  }
  // Reader for a sub-table (absent table: a reader that yields nothing).
  Reader child(const char* key) { return Reader(table(key), key_name(key), err_); }
  Reader element(const toml::array* a, std::size_t i, const char* key) {
    return Reader((*a)[i].as_table(), key_name(key) + "[" + std::to_string(i) + "]", err_);
  }
  bool present() const { return t_ != nullptr; }

  // Any key present but never asked for is an error: it is a typo or an unsupported option.
  void finish() {
    if (t_ == nullptr || !err_.ok) return;
    for (const auto& kv : *t_) {
      const std::string k(kv.first.str());
      if (used_.count(k) == 0) {
        fail(k, "unknown key");
        return;
      }
    }
  }

 private:
  const toml::table* t_;
  std::string prefix_;
  ScenarioError& err_;
  std::set<std::string> used_;
};

bool parse_texture_kind(const std::string& s, TextureKind& k) {
  static const struct {
    const char* name;
    TextureKind kind;
  } kNames[] = {{"plain", TextureKind::kPlain},   {"carpet", TextureKind::kCarpet},
                {"gravel", TextureKind::kGravel}, {"paper", TextureKind::kPaper},
                {"checker", TextureKind::kChecker}, {"file", TextureKind::kFile}};
  for (const auto& n : kNames) {
    if (s == n.name) {
      k = n.kind;
      return true;
    }
  }
  return false;
}

void read_texture(Reader& parent, const char* key, TextureSpec& tex) {
  Reader r = parent.child(key);
  if (!r.present()) return;
  std::string kind;
  r.str("kind", kind);
  if (r.ok() && !kind.empty() && !parse_texture_kind(kind, tex.kind)) {
    r.fail("kind", "must be one of plain, carpet, gravel, paper, checker, file (got '" + kind + "')");
  }
  r.str("file", tex.file);
  if (r.ok() && !tex.file.empty() && kind.empty()) tex.kind = TextureKind::kFile;
  r.num("texel_m", tex.texel_m);
  r.integer("size_px", tex.size_px);
  r.num("mean_dn", tex.mean_dn);
  r.num("contrast", tex.contrast);
  r.u32("seed", tex.seed);
  r.num("checker_m", tex.checker_m);
  r.finish();
}

void read_vehicle(Reader& root, VehicleSpec& v) {
  Reader r = root.child("vehicle");
  r.arr("start_xy_m", v.start_xy_m);
  r.num("start_height_m", v.start_height_m);
  r.num("start_yaw_deg", v.start_yaw_deg);
  r.boolean("start_armed", v.start_armed);
  r.num("mass_kg", v.mass_kg);
  r.arr("inertia_kgm2", v.inertia_kgm2);
  r.num("arm_length_m", v.arm_length_m);
  r.num("gear_half_width_m", v.gear_half_width_m);
  r.num("gear_height_m", v.gear_height_m);
  r.num("body_radius_m", v.body_radius_m);
  r.num("motor_tau_s", v.motor_tau_s);
  r.num("motor_spindown_tau_s", v.motor_spindown_tau_s);
  r.num("motor_max_thrust_n", v.motor_max_thrust_n);
  r.num("yaw_torque_per_thrust_m", v.yaw_torque_per_thrust_m);
  r.num("drag_linear_n_per_mps", v.drag_linear_n_per_mps);
  r.num("drag_rot_nm_per_radps", v.drag_rot_nm_per_radps);
  r.num("max_tilt_deg", v.max_tilt_deg);
  r.num("att_natural_freq_radps", v.att_natural_freq_radps);
  r.num("att_damping", v.att_damping);
  r.num("yaw_natural_freq_radps", v.yaw_natural_freq_radps);
  r.finish();
}

void read_contact(Reader& root, ContactSpec& c) {
  Reader r = root.child("contact");
  r.num("stiffness_n_per_m", c.stiffness_n_per_m);
  r.num("damping_ns_per_m", c.damping_ns_per_m);
  r.num("friction", c.friction);
  r.num("wall_stiffness_n_per_m", c.wall_stiffness_n_per_m);
  r.integer("substeps", c.substeps);
  r.finish();
}

void read_camera(Reader& root, CameraSpec& c) {
  Reader r = root.child("camera");
  r.boolean("present", c.present);
  std::string mount;
  r.str("mount", mount);
  if (r.ok() && !mount.empty()) {
    if (mount == "down") {
      c.mount = MountKind::kDown;
    } else if (mount == "forward") {
      c.mount = MountKind::kForward;
    } else if (mount == "custom") {
      c.mount = MountKind::kCustom;
    } else {
      r.fail("mount", "must be down, forward or custom (got '" + mount + "')");
    }
  }
  r.arr("rotation_cb", c.rotation_cb);
  r.arr("lever_arm_m", c.lever_arm_m);
  r.integer("width_px", c.width_px);
  r.integer("height_px", c.height_px);
  r.num("fx_px", c.fx_px);
  r.num("fy_px", c.fy_px);
  r.num("cx_px", c.cx_px);
  r.num("cy_px", c.cy_px);
  r.num("k1", c.k1);
  r.num("k2", c.k2);
  r.num("rate_hz", c.rate_hz);
  r.num("exposure_us", c.exposure_us);
  r.num("gain", c.gain);
  r.num("noise_dn", c.noise_dn);
  r.num("drop_probability", c.drop_probability);
  const toml::array* ch = r.array_of_tables("exposure_change");
  if (ch != nullptr) {
    for (std::size_t i = 0; i < ch->size() && r.ok(); ++i) {
      Reader e = r.element(ch, i, "exposure_change");
      CameraSpec::ExposureChange x;
      e.num("t_s", x.t_s);
      e.num("exposure_us", x.exposure_us);
      e.finish();
      c.exposure_changes.push_back(x);
    }
  }
  r.finish();
}

void read_sensors(Reader& root, Scenario& sc) {
  Reader p = root.child("pose");
  p.num("rate_hz", sc.pose.rate_hz);
  p.num("latency_ms", sc.pose.latency_ms);
  p.num("position_noise_m", sc.pose.position_noise_m);
  p.num("attitude_noise_rad", sc.pose.attitude_noise_rad);
  p.num("dropout_probability", sc.pose.dropout_probability);
  p.finish();
  Reader i = root.child("imu");
  i.num("rate_hz", sc.imu.rate_hz);
  i.num("accel_noise_mps2", sc.imu.accel_noise_mps2);
  i.num("accel_bias_mps2", sc.imu.accel_bias_mps2);
  i.num("vibration_mps2", sc.imu.vibration_mps2);
  i.boolean("gyro", sc.imu.gyro);
  i.num("gyro_noise_radps", sc.imu.gyro_noise_radps);
  i.finish();
  Reader w = root.child("wind");
  w.arr("mean_mps", sc.wind.mean_mps);
  w.num("gust_sigma_mps", sc.wind.gust_sigma_mps);
  w.num("gust_tau_s", sc.wind.gust_tau_s);
  w.finish();
}

void read_box(Reader& r, BoxSpec& b) {
  r.str("name", b.name);
  r.arr("size_m", b.size_m);
  r.arr("center_xy_m", b.center_xy_m);
  r.num("base_z_m", b.base_z_m);
  r.num("yaw_deg", b.yaw_deg);
  read_texture(r, "top", b.top);
  read_texture(r, "side", b.side);
  r.finish();
}

void read_wall(Reader& r, WallSpec& w) {
  r.str("name", w.name);
  r.arr("center_xy_m", w.center_xy_m);
  r.num("yaw_deg", w.yaw_deg);
  r.num("width_m", w.width_m);
  r.num("height_m", w.height_m);
  r.num("base_z_m", w.base_z_m);
  read_texture(r, "texture", w.texture);
  const toml::array* ops = r.array_of_tables("openings");
  if (ops != nullptr) {
    for (std::size_t i = 0; i < ops->size() && r.ok(); ++i) {
      Reader o = r.element(ops, i, "openings");
      OpeningSpec op;
      o.arr("center_m", op.center_m);
      o.arr("size_m", op.size_m);
      o.finish();
      w.openings.push_back(op);
    }
  }
  r.finish();
}

void read_scene(Reader& root, SceneSpec& s) {
  Reader r = root.child("scene");
  read_texture(r, "floor", s.floor);
  r.num("floor_half_size_m", s.floor_half_size_m);
  r.num("background_dn", s.background_dn);
  r.arr("light_dir", s.light_dir);
  r.num("ambient", s.ambient);
  const toml::array* boxes = r.array_of_tables("boxes");
  if (boxes != nullptr) {
    s.boxes.clear();
    for (std::size_t i = 0; i < boxes->size() && r.ok(); ++i) {
      Reader b = r.element(boxes, i, "boxes");
      BoxSpec box;
      read_box(b, box);
      s.boxes.push_back(box);
    }
  }
  const toml::array* walls = r.array_of_tables("walls");
  if (walls != nullptr) {
    s.walls.clear();
    for (std::size_t i = 0; i < walls->size() && r.ok(); ++i) {
      Reader w = r.element(walls, i, "walls");
      WallSpec wall;
      read_wall(w, wall);
      s.walls.push_back(wall);
    }
  }
  r.finish();
}

void read_mission(Reader& root, MissionSpec& m) {
  Reader r = root.child("mission");
  std::string kind;
  r.str("kind", kind);
  if (r.ok() && !kind.empty()) {
    if (kind == "landing") {
      m.kind = MissionKind::kLanding;
    } else if (kind == "ingress") {
      m.kind = MissionKind::kIngress;
    } else {
      r.fail("kind", "must be landing or ingress (got '" + kind + "')");
    }
  }
  r.str("target_box", m.target_box);
  r.str("target_wall", m.target_wall);
  r.integer("target_opening", m.target_opening);
  r.num("takeoff_altitude_m", m.takeoff_altitude_m);
  r.arr("search_center_xy_m", m.search_center_xy_m);
  r.num("search_radius_m", m.search_radius_m);
  r.num("search_heading_deg", m.search_heading_deg);
  r.finish();
}

ScenarioError read_root(const toml::table& root, Scenario& sc) {
  ScenarioError err;
  // Start from an empty scene so that a file describes everything it shows.
  sc = Scenario{};
  Reader r(&root, "", err);
  Reader s = r.child("scenario");
  s.str("name", sc.name);
  s.u64("seed", sc.seed);
  s.num("duration_s", sc.duration_s);
  s.finish();
  read_vehicle(r, sc.vehicle);
  read_contact(r, sc.contact);
  read_camera(r, sc.camera);
  read_sensors(r, sc);
  read_scene(r, sc.scene);
  read_mission(r, sc.mission);
  r.finish();
  return err;
}

// ---- validation ------------------------------------------------------------------------

struct Check {
  ScenarioError err;
  void range(const std::string& key, double v, double lo, double hi) {
    if (err.ok && !(v >= lo && v <= hi)) {
      err.ok = false;
      err.key = key;
      std::ostringstream m;
      m << "out of range: " << v << " not in [" << lo << ", " << hi << "]";
      err.message = m.str();
    }
  }
  void rule(bool good, const std::string& key, const std::string& msg) {
    if (err.ok && !good) {
      err.ok = false;
      err.key = key;
      err.message = msg;
    }
  }
};

bool is_pow2(int v) { return v > 0 && (v & (v - 1)) == 0; }

void check_texture(Check& c, const std::string& k, const TextureSpec& t) {
  c.range(k + ".texel_m", t.texel_m, 1e-4, 0.1);
  c.rule(is_pow2(t.size_px) && t.size_px >= 64 && t.size_px <= 4096, k + ".size_px",
         "must be a power of two in [64, 4096]");
  c.range(k + ".mean_dn", t.mean_dn, 0.0, 255.0);
  c.range(k + ".contrast", t.contrast, 0.0, 4.0);
  c.range(k + ".checker_m", t.checker_m, 1e-3, 10.0);
  if (t.kind == TextureKind::kFile) {
    c.rule(!t.file.empty(), k + ".file", "texture kind 'file' needs a file path");
    std::ifstream f(t.file, std::ios::binary);
    c.rule(f.good(), k + ".file", "texture file not found or unreadable: '" + t.file + "'");
  }
}

void check_vehicle(Check& c, const VehicleSpec& v) {
  c.range("vehicle.start_xy_m[0]", v.start_xy_m[0], -50, 50);
  c.range("vehicle.start_xy_m[1]", v.start_xy_m[1], -50, 50);
  c.range("vehicle.start_height_m", v.start_height_m, 0.0, 20.0);
  c.range("vehicle.start_yaw_deg", v.start_yaw_deg, -360, 360);
  c.range("vehicle.mass_kg", v.mass_kg, 0.1, 10.0);
  for (int i = 0; i < 3; ++i) c.range("vehicle.inertia_kgm2", v.inertia_kgm2[i], 1e-5, 1.0);
  c.range("vehicle.arm_length_m", v.arm_length_m, 0.02, 1.0);
  c.range("vehicle.gear_half_width_m", v.gear_half_width_m, 0.01, 0.5);
  c.range("vehicle.gear_height_m", v.gear_height_m, 0.0, 0.5);
  c.range("vehicle.body_radius_m", v.body_radius_m, 0.01, 1.0);
  c.range("vehicle.motor_tau_s", v.motor_tau_s, 0.002, 1.0);
  c.range("vehicle.motor_spindown_tau_s", v.motor_spindown_tau_s, 0.002, 5.0);
  c.range("vehicle.motor_max_thrust_n", v.motor_max_thrust_n, 0.1, 100.0);
  c.rule(4.0 * v.motor_max_thrust_n > v.mass_kg * 9.81 * 1.1, "vehicle.motor_max_thrust_n",
         "four motors cannot lift the vehicle with 10% margin");
  c.range("vehicle.yaw_torque_per_thrust_m", v.yaw_torque_per_thrust_m, 0.0, 0.2);
  c.range("vehicle.drag_linear_n_per_mps", v.drag_linear_n_per_mps, 0.0, 10.0);
  c.range("vehicle.drag_rot_nm_per_radps", v.drag_rot_nm_per_radps, 0.0, 1.0);
  c.range("vehicle.max_tilt_deg", v.max_tilt_deg, 1.0, 60.0);
  c.range("vehicle.att_natural_freq_radps", v.att_natural_freq_radps, 1.0, 60.0);
  c.range("vehicle.att_damping", v.att_damping, 0.1, 3.0);
  c.range("vehicle.yaw_natural_freq_radps", v.yaw_natural_freq_radps, 0.5, 30.0);
}

void check_sensors(Check& c, const Scenario& sc) {
  const ContactSpec& k = sc.contact;
  c.range("contact.stiffness_n_per_m", k.stiffness_n_per_m, 100.0, 50000.0);
  c.range("contact.damping_ns_per_m", k.damping_ns_per_m, 0.0, 1000.0);
  c.range("contact.friction", k.friction, 0.0, 2.0);
  c.range("contact.wall_stiffness_n_per_m", k.wall_stiffness_n_per_m, 0.0, 50000.0);
  c.range("contact.substeps", k.substeps, 1, 16);
  const CameraSpec& m = sc.camera;
  c.range("camera.width_px", m.width_px, 16, 4096);
  c.range("camera.height_px", m.height_px, 16, 4096);
  c.range("camera.fx_px", m.fx_px, 10.0, 20000.0);
  c.range("camera.fy_px", m.fy_px, 10.0, 20000.0);
  c.range("camera.cx_px", m.cx_px, 0.0, m.width_px - 1.0);
  c.range("camera.cy_px", m.cy_px, 0.0, m.height_px - 1.0);
  c.range("camera.k1", m.k1, -1.0, 1.0);
  c.range("camera.k2", m.k2, -1.0, 1.0);
  c.range("camera.rate_hz", m.rate_hz, 0.1, 200.0);
  c.range("camera.exposure_us", m.exposure_us, 10.0, 100000.0);
  c.range("camera.gain", m.gain, 0.01, 16.0);
  c.range("camera.noise_dn", m.noise_dn, 0.0, 50.0);
  c.range("camera.drop_probability", m.drop_probability, 0.0, 1.0);
  for (int i = 0; i < 3; ++i) c.range("camera.lever_arm_m", m.lever_arm_m[i], -1.0, 1.0);
  if (m.mount == MountKind::kCustom) {
    // The custom rotation must be a proper rotation (orthonormal, det +1).
    const auto& R = m.rotation_cb;
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        double d = 0.0;
        for (int k2 = 0; k2 < 3; ++k2) d += R[3 * i + k2] * R[3 * j + k2];
        worst = std::fmax(worst, std::fabs(d - (i == j ? 1.0 : 0.0)));
      }
    }
    const double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                       R[2] * (R[3] * R[7] - R[4] * R[6]);
    c.rule(worst < 1e-6 && det > 0.0, "camera.rotation_cb", "must be a rotation matrix (orthonormal, det +1)");
  }
  double last_t = -1.0;
  for (std::size_t i = 0; i < m.exposure_changes.size(); ++i) {
    const std::string k = "camera.exposure_change[" + std::to_string(i) + "]";
    c.rule(m.exposure_changes[i].t_s > last_t, k + ".t_s", "must be >= 0 and increasing");
    c.range(k + ".exposure_us", m.exposure_changes[i].exposure_us, 10.0, 100000.0);
    last_t = m.exposure_changes[i].t_s;
  }
  c.range("pose.rate_hz", sc.pose.rate_hz, 1.0, 1000.0);
  c.range("pose.latency_ms", sc.pose.latency_ms, 0.0, 500.0);
  c.range("pose.position_noise_m", sc.pose.position_noise_m, 0.0, 1.0);
  c.range("pose.attitude_noise_rad", sc.pose.attitude_noise_rad, 0.0, 0.5);
  c.range("pose.dropout_probability", sc.pose.dropout_probability, 0.0, 1.0);
  c.rule(sc.pose.latency_ms * sc.pose.rate_hz / 1000.0 < 60.0, "pose.latency_ms",
         "more than 60 samples in flight (latency x rate)");
  c.range("imu.rate_hz", sc.imu.rate_hz, 500.0, 1000.0);
  c.rule(std::fabs(1000.0 / sc.imu.rate_hz - std::round(1000.0 / sc.imu.rate_hz)) < 1e-9, "imu.rate_hz",
         "must divide the 1 kHz physics rate (500 or 1000)");
  c.range("imu.accel_noise_mps2", sc.imu.accel_noise_mps2, 0.0, 10.0);
  c.range("imu.accel_bias_mps2", sc.imu.accel_bias_mps2, 0.0, 5.0);
  c.range("imu.vibration_mps2", sc.imu.vibration_mps2, 0.0, 50.0);
  c.range("imu.gyro_noise_radps", sc.imu.gyro_noise_radps, 0.0, 1.0);
  for (int i = 0; i < 3; ++i) c.range("wind.mean_mps", sc.wind.mean_mps[i], -20.0, 20.0);
  c.range("wind.gust_sigma_mps", sc.wind.gust_sigma_mps, 0.0, 10.0);
  c.range("wind.gust_tau_s", sc.wind.gust_tau_s, 0.05, 100.0);
}

// Footprint corners of a box in world x/y.
void box_corners(const BoxSpec& b, double xs[4], double ys[4]) {
  const double c = std::cos(b.yaw_deg * M_PI / 180.0), s = std::sin(b.yaw_deg * M_PI / 180.0);
  const double hx = 0.5 * b.size_m[0], hy = 0.5 * b.size_m[1];
  const double lx[4] = {hx, -hx, -hx, hx}, ly[4] = {hy, hy, -hy, -hy};
  for (int i = 0; i < 4; ++i) {
    xs[i] = b.center_xy_m[0] + c * lx[i] - s * ly[i];
    ys[i] = b.center_xy_m[1] + s * lx[i] + c * ly[i];
  }
}

// Separating-axis test of two yawed rectangles (footprints).
bool footprints_overlap(const BoxSpec& a, const BoxSpec& b) {
  double ax[4], ay[4], bx[4], by[4];
  box_corners(a, ax, ay);
  box_corners(b, bx, by);
  const double yaws[2] = {a.yaw_deg, b.yaw_deg};
  for (double yaw : yaws) {
    for (int k = 0; k < 2; ++k) {
      const double ang = yaw * M_PI / 180.0 + k * M_PI / 2.0;
      const double nx = std::cos(ang), ny = std::sin(ang);
      double amin = 1e30, amax = -1e30, bmin = 1e30, bmax = -1e30;
      for (int i = 0; i < 4; ++i) {
        const double pa = ax[i] * nx + ay[i] * ny, pb = bx[i] * nx + by[i] * ny;
        amin = std::fmin(amin, pa);
        amax = std::fmax(amax, pa);
        bmin = std::fmin(bmin, pb);
        bmax = std::fmax(bmax, pb);
      }
      if (amax <= bmin + 1e-9 || bmax <= amin + 1e-9) return false;
    }
  }
  return true;
}

void check_scene(Check& c, const SceneSpec& s) {
  check_texture(c, "scene.floor", s.floor);
  c.range("scene.floor_half_size_m", s.floor_half_size_m, 1.0, 500.0);
  c.range("scene.background_dn", s.background_dn, 0.0, 255.0);
  c.range("scene.ambient", s.ambient, 0.0, 1.0);
  c.rule(std::fabs(s.light_dir[0]) + std::fabs(s.light_dir[1]) + std::fabs(s.light_dir[2]) > 1e-6,
         "scene.light_dir", "must not be the zero vector");
  c.rule(s.boxes.size() <= kMaxBoxes, "scene.boxes", "at most 8 boxes");
  c.rule(s.walls.size() <= kMaxWalls, "scene.walls", "at most 8 walls");
  for (std::size_t i = 0; i < s.boxes.size() && c.err.ok; ++i) {
    const BoxSpec& b = s.boxes[i];
    const std::string k = "scene.boxes[" + std::to_string(i) + "]";
    c.rule(!b.name.empty(), k + ".name", "every box needs a name");
    for (std::size_t j = 0; j < i; ++j) c.rule(s.boxes[j].name != b.name, k + ".name", "duplicate box name '" + b.name + "'");
    for (int a = 0; a < 3; ++a) c.range(k + ".size_m", b.size_m[a], 0.01, 20.0);
    c.rule(b.base_z_m >= 0.0, k + ".base_z_m", "box under the floor (base_z_m < 0)");
    c.range(k + ".base_z_m", b.base_z_m, 0.0, 20.0);
    c.range(k + ".yaw_deg", b.yaw_deg, -360.0, 360.0);
    for (int a = 0; a < 2; ++a) {
      c.rule(std::fabs(b.center_xy_m[a]) + 0.5 * std::hypot(b.size_m[0], b.size_m[1]) < s.floor_half_size_m,
             k + ".center_xy_m", "box lies outside the floor");
    }
    check_texture(c, k + ".top", b.top);
    check_texture(c, k + ".side", b.side);
    for (std::size_t j = 0; j < i && c.err.ok; ++j) {
      const BoxSpec& o = s.boxes[j];
      const bool z_overlap = b.base_z_m < o.base_z_m + o.size_m[2] - 1e-9 && o.base_z_m < b.base_z_m + b.size_m[2] - 1e-9;
      c.rule(!(z_overlap && footprints_overlap(b, o)), k, "overlaps box '" + o.name + "'");
    }
  }
  for (std::size_t i = 0; i < s.walls.size() && c.err.ok; ++i) {
    const WallSpec& w = s.walls[i];
    const std::string k = "scene.walls[" + std::to_string(i) + "]";
    c.rule(!w.name.empty(), k + ".name", "every wall needs a name");
    for (std::size_t j = 0; j < i; ++j) c.rule(s.walls[j].name != w.name, k + ".name", "duplicate wall name '" + w.name + "'");
    c.range(k + ".width_m", w.width_m, 0.05, 100.0);
    c.range(k + ".height_m", w.height_m, 0.05, 50.0);
    c.range(k + ".base_z_m", w.base_z_m, 0.0, 50.0);
    c.range(k + ".yaw_deg", w.yaw_deg, -360.0, 360.0);
    check_texture(c, k + ".texture", w.texture);
    c.rule(w.openings.size() <= kMaxOpenings, k + ".openings", "at most 4 openings per wall");
    for (std::size_t j = 0; j < w.openings.size() && c.err.ok; ++j) {
      const OpeningSpec& o = w.openings[j];
      const std::string ko = k + ".openings[" + std::to_string(j) + "]";
      c.rule(o.size_m[0] > 0.0 && o.size_m[1] > 0.0, ko + ".size_m", "must be > 0");
      c.rule(o.size_m[0] < w.width_m && o.size_m[1] < w.height_m, ko + ".size_m", "opening larger than its wall");
      c.rule(std::fabs(o.center_m[0]) + 0.5 * o.size_m[0] < 0.5 * w.width_m &&
                 o.center_m[1] - 0.5 * o.size_m[1] > w.base_z_m &&
                 o.center_m[1] + 0.5 * o.size_m[1] < w.base_z_m + w.height_m,
             ko + ".center_m", "opening extends past the edge of its wall");
      for (std::size_t q = 0; q < j; ++q) {
        const OpeningSpec& p = w.openings[q];
        const bool ov = std::fabs(o.center_m[0] - p.center_m[0]) < 0.5 * (o.size_m[0] + p.size_m[0]) &&
                        std::fabs(o.center_m[1] - p.center_m[1]) < 0.5 * (o.size_m[1] + p.size_m[1]);
        c.rule(!ov, ko, "overlaps another opening of the same wall");
      }
    }
  }
}

void check_mission(Check& c, const Scenario& sc) {
  const MissionSpec& m = sc.mission;
  c.range("mission.takeoff_altitude_m", m.takeoff_altitude_m, 0.2, 10.0);
  c.range("mission.search_radius_m", m.search_radius_m, 0.0, 50.0);
  c.range("mission.search_heading_deg", m.search_heading_deg, -360.0, 360.0);
  c.range("scenario.duration_s", sc.duration_s, 0.1, 3600.0);
  if (m.kind == MissionKind::kLanding) {
    c.rule(!m.target_box.empty(), "mission.target_box", "a landing mission needs a target box");
    c.rule(find_box(sc, m.target_box) >= 0, "mission.target_box", "no box named '" + m.target_box + "'");
  } else {
    const int w = find_wall(sc, m.target_wall);
    c.rule(w >= 0, "mission.target_wall", "no wall named '" + m.target_wall + "'");
    if (w >= 0) {
      const int n = static_cast<int>(sc.scene.walls[static_cast<std::size_t>(w)].openings.size());
      // A wall with no opening is a legal ingress scene: the autonomy must find nothing.
      c.rule(n == 0 ? m.target_opening == 0 : (m.target_opening >= 0 && m.target_opening < n),
             "mission.target_opening", "index out of range for the wall's openings");
    }
  }
  // The vehicle must not start inside a box.
  const double z0 = sc.vehicle.start_height_m;
  for (std::size_t i = 0; i < sc.scene.boxes.size(); ++i) {
    const BoxSpec& b = sc.scene.boxes[i];
    const double c0 = std::cos(b.yaw_deg * M_PI / 180.0), s0 = std::sin(b.yaw_deg * M_PI / 180.0);
    const double dx = sc.vehicle.start_xy_m[0] - b.center_xy_m[0], dy = sc.vehicle.start_xy_m[1] - b.center_xy_m[1];
    const double lx = c0 * dx + s0 * dy, ly = -s0 * dx + c0 * dy;
    const double reach = sc.vehicle.gear_half_width_m * 1.5;
    const bool inside = std::fabs(lx) < 0.5 * b.size_m[0] + reach && std::fabs(ly) < 0.5 * b.size_m[1] + reach &&
                        z0 < b.base_z_m + b.size_m[2] && z0 + sc.vehicle.gear_height_m > b.base_z_m;
    c.rule(!inside, "vehicle.start_xy_m", "vehicle starts inside box '" + b.name + "'");
  }
}

}  // namespace

ScenarioError validate_scenario(const Scenario& sc) {
  Check c;
  c.rule(!sc.name.empty(), "scenario.name", "must not be empty");
  check_vehicle(c, sc.vehicle);
  check_sensors(c, sc);
  check_scene(c, sc.scene);
  check_mission(c, sc);
  return c.err;
}

ScenarioError load_scenario_string(const std::string& text, Scenario& out) {
  ScenarioError err;
  try {
    toml::table root = toml::parse(text);
    err = read_root(root, out);
  } catch (const toml::parse_error& e) {
    err.ok = false;
    std::ostringstream m;
    m << "TOML syntax error at line " << e.source().begin.line << ": " << e.description();
    err.key = "(file)";
    err.message = m.str();
  } catch (const std::exception& e) {
    err.ok = false;
    err.key = "(file)";
    err.message = e.what();
  }
  if (!err.ok) return err;
  return validate_scenario(out);
}

ScenarioError load_scenario_file(const std::string& path, Scenario& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f.good()) {
    ScenarioError err;
    err.ok = false;
    err.key = "(file)";
    err.message = "cannot open scenario file '" + path + "'";
    return err;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  return load_scenario_string(ss.str(), out);
}

int find_box(const Scenario& sc, const std::string& name) {
  for (std::size_t i = 0; i < sc.scene.boxes.size(); ++i) {
    if (sc.scene.boxes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int find_wall(const Scenario& sc, const std::string& name) {
  for (std::size_t i = 0; i < sc.scene.walls.size(); ++i) {
    if (sc.scene.walls[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

TextureSpec make_texture(TextureKind kind, double texel_m, double mean_dn, std::uint32_t seed) {
  TextureSpec t;
  t.kind = kind;
  t.texel_m = texel_m;
  t.mean_dn = mean_dn;
  t.seed = seed;
  return t;
}

Scenario default_landing_scenario() {
  Scenario sc;
  sc.name = "default_landing";
  sc.scene.floor = make_texture(TextureKind::kCarpet, 0.003, 110.0, 1);
  sc.scene.floor.size_px = 2048;
  BoxSpec b;
  b.name = "platform";
  b.size_m = {0.432, 0.279, 0.109};
  b.center_xy_m = {1.8, 0.6};
  b.yaw_deg = 15.0;
  b.top = make_texture(TextureKind::kPaper, 0.001, 170.0, 2);
  b.top.size_px = 512;
  b.side = make_texture(TextureKind::kPaper, 0.001, 150.0, 3);
  b.side.size_px = 512;
  sc.scene.boxes.push_back(b);
  sc.mission.kind = MissionKind::kLanding;
  sc.mission.target_box = "platform";
  return sc;
}

Scenario default_ingress_scenario() {
  Scenario sc;
  sc.name = "default_ingress";
  sc.camera.mount = MountKind::kForward;
  sc.camera.lever_arm_m = {0.08, 0.0, 0.0};
  sc.scene.floor = make_texture(TextureKind::kCarpet, 0.003, 100.0, 1);
  sc.scene.floor.size_px = 2048;
  WallSpec front;
  front.name = "front";
  front.center_xy_m = {3.0, 0.0};
  front.yaw_deg = 90.0;  // axis along +y, normal toward -x (the start side)
  front.width_m = 4.0;
  front.height_m = 2.5;
  front.texture = make_texture(TextureKind::kGravel, 0.002, 140.0, 4);
  OpeningSpec op;
  op.center_m = {0.0, 1.2};
  op.size_m = {0.6, 0.6};
  front.openings.push_back(op);
  sc.scene.walls.push_back(front);
  WallSpec back;
  back.name = "back";
  back.center_xy_m = {6.0, 0.0};
  back.yaw_deg = 90.0;
  back.width_m = 6.0;
  back.height_m = 2.5;
  back.texture = make_texture(TextureKind::kPaper, 0.003, 120.0, 5);
  sc.scene.walls.push_back(back);
  sc.mission.kind = MissionKind::kIngress;
  sc.mission.target_wall = "front";
  sc.mission.target_opening = 0;
  sc.mission.takeoff_altitude_m = 1.2;
  return sc;
}

const char* to_string(TextureKind k) {
  switch (k) {
    case TextureKind::kPlain: return "plain";
    case TextureKind::kCarpet: return "carpet";
    case TextureKind::kGravel: return "gravel";
    case TextureKind::kPaper: return "paper";
    case TextureKind::kChecker: return "checker";
    case TextureKind::kFile: return "file";
  }
  return "?";
}
const char* to_string(MountKind k) {
  switch (k) {
    case MountKind::kDown: return "down";
    case MountKind::kForward: return "forward";
    case MountKind::kCustom: return "custom";
  }
  return "?";
}
const char* to_string(MissionKind k) { return k == MissionKind::kLanding ? "landing" : "ingress"; }

}  // namespace sim
