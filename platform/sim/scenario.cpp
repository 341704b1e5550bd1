// Scenario validation (cross-field rules on top of the schema's ranges), builders and names.
// Loading is scenario_load.cpp; every key's type, unit and range is scenario_schema.cpp.
#include "scenario.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "apps/autonomy/mission_types.hpp"
#include "scenario_schema.hpp"

namespace sim {
namespace {

// ---- validation ------------------------------------------------------------------------

struct Check {
  ScenarioError err;
  void range(const std::string& key, double v, double lo, double hi) {
    if (err.ok && !(v >= lo && v <= hi)) {
      std::ostringstream m;
      m << "out of range: " << v << " not in [" << lo << ", " << hi << "]";
      schema::fail(err, key, m.str());
    }
  }
  void rule(bool good, const std::string& key, const std::string& msg) {
    if (!good) schema::fail(err, key, msg);
  }
  template <class S>
  void ranges(const schema::Section<S>& sec, const S& s, const std::string& path) {
    schema::check_ranges(sec, s, path, err);
  }
};

bool is_pow2(int v) { return v > 0 && (v & (v - 1)) == 0; }

void check_texture(Check& c, const std::string& k, const TextureSpec& t) {
  c.ranges(schema::texture_section(), t, k);
  c.rule(is_pow2(t.size_px), k + ".size_px", "must be a power of two in [64, 4096]");
  if (t.kind == TextureKind::kFile) {
    c.rule(!t.file.empty(), k + ".file", "texture kind 'file' needs a file path");
    std::ifstream f(t.file, std::ios::binary);
    c.rule(f.good(), k + ".file", "texture file not found or unreadable: '" + t.file + "'");
  }
}

void check_vehicle(Check& c, const VehicleSpec& v) {
  c.ranges(schema::vehicle_section(), v, "vehicle");
  c.rule(4.0 * v.motor_max_thrust_n > v.mass_kg * 9.81 * 1.1, "vehicle.motor_max_thrust_n",
         "four motors cannot lift the vehicle with 10% margin");
}

void check_sensors(Check& c, const Scenario& sc) {
  c.ranges(schema::contact_section(), sc.contact, "contact");
  const CameraSpec& m = sc.camera;
  c.ranges(schema::camera_section(), m, "camera");
  c.range("camera.cx_px", m.cx_px, 0.0, m.width_px - 1.0);  // inside the image
  c.range("camera.cy_px", m.cy_px, 0.0, m.height_px - 1.0);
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
    c.ranges(schema::exposure_change_section(), m.exposure_changes[i], k);
    last_t = m.exposure_changes[i].t_s;
  }
  const FlightCameraSpec& f = sc.flight_camera;
  c.ranges(schema::flight_camera_section(), f, "flight_camera");
  const double flight_cx = m.cx_px + f.cx_error_px, flight_cy = m.cy_px + f.cy_error_px;
  c.rule(flight_cx >= 0.0 && flight_cx <= m.width_px - 1.0, "flight_camera.cx_error_px",
         "camera.cx_px + cx_error_px must lie inside the image");
  c.rule(flight_cy >= 0.0 && flight_cy <= m.height_px - 1.0, "flight_camera.cy_error_px",
         "camera.cy_px + cy_error_px must lie inside the image");
  c.rule(std::fabs(m.k1 + f.k1_error) <= 1.0, "flight_camera.k1_error", "camera.k1 + k1_error must lie in [-1, 1]");
  c.ranges(schema::pose_section(), sc.pose, "pose");
  c.rule(sc.pose.latency_ms * sc.pose.rate_hz / 1000.0 < 60.0, "pose.latency_ms",
         "more than 60 samples in flight (latency x rate)");
  c.ranges(schema::imu_section(), sc.imu, "imu");
  c.rule(std::fabs(1000.0 / sc.imu.rate_hz - std::round(1000.0 / sc.imu.rate_hz)) < 1e-9, "imu.rate_hz",
         "must divide the 1 kHz physics rate (500 or 1000)");
  c.ranges(schema::range_section(), sc.range, "range");
  c.rule(sc.range.min_range_m < sc.range.max_range_m, "range.min_range_m", "must be below range.max_range_m");
  c.ranges(schema::baro_section(), sc.baro, "baro");
  c.ranges(schema::wind_section(), sc.wind, "wind");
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
  c.ranges(schema::scene_section(), s, "scene");
  check_texture(c, "scene.floor", s.floor);
  c.rule(std::fabs(s.light_dir[0]) + std::fabs(s.light_dir[1]) + std::fabs(s.light_dir[2]) > 1e-6,
         "scene.light_dir", "must not be the zero vector");
  c.rule(s.boxes.size() <= kMaxBoxes, "scene.boxes", "at most 8 boxes");
  c.rule(s.walls.size() <= kMaxWalls, "scene.walls", "at most 8 walls");
  for (std::size_t i = 0; i < s.boxes.size() && c.err.ok; ++i) {
    const BoxSpec& b = s.boxes[i];
    const std::string k = "scene.boxes[" + std::to_string(i) + "]";
    c.rule(!b.name.empty(), k + ".name", "every box needs a name");
    for (std::size_t j = 0; j < i; ++j) c.rule(s.boxes[j].name != b.name, k + ".name", "duplicate box name '" + b.name + "'");
    c.rule(b.base_z_m >= 0.0, k + ".base_z_m", "box under the floor (base_z_m < 0)");
    c.ranges(schema::box_section(), b, k);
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
    c.ranges(schema::wall_section(), w, k);
    check_texture(c, k + ".texture", w.texture);
    c.rule(w.openings.size() <= kMaxOpenings, k + ".openings", "at most 4 openings per wall");
    for (std::size_t j = 0; j < w.openings.size() && c.err.ok; ++j) {
      const OpeningSpec& o = w.openings[j];
      const std::string ko = k + ".openings[" + std::to_string(j) + "]";
      c.ranges(schema::opening_section(), o, ko);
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
  c.ranges(schema::mission_section(), m, "mission");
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

namespace {
bool is_autonomy_phase(const std::string& name) {
  for (int m = 0; m < 64; ++m) {
    const char* n = autonomy::to_string(static_cast<autonomy::Mode>(m));
    if (std::strcmp(n, "?") == 0) break;
    if (name == n) return true;
  }
  return false;
}

void check_faults(Check& c, const Scenario& sc) {
  c.rule(sc.faults.size() <= kMaxFaults, "faults", "at most 8 faults");
  for (std::size_t i = 0; i < sc.faults.size() && c.err.ok; ++i) {
    const FaultSpec& f = sc.faults[i];
    const std::string k = "faults[" + std::to_string(i) + "]";
    c.ranges(schema::fault_section(), f, k);
    const bool timed = f.at_s >= 0.0, phased = !f.at_phase.empty();
    c.rule(timed != phased, k, "give exactly one trigger: at_s >= 0 or at_phase");
    c.rule(!phased || is_autonomy_phase(f.at_phase), k + ".at_phase",
           "'" + f.at_phase + "' is not an autonomy phase (idle, takeoff, hold, detection, refinement, ...)");
    c.rule(!f.camera || f.kind == FaultKind::kLinkLoss, k + ".camera", "only a link_loss cuts the camera link as well");
    c.rule(f.table == "control" || f.table == "autonomy", k + ".table", "'" + f.table + "' is not control or autonomy");
  }
}
}  // namespace

ScenarioError validate_scenario(const Scenario& sc) {
  Check c;
  c.rule(!sc.name.empty(), "scenario.name", "must not be empty");
  c.ranges(schema::scenario_section(), sc, "scenario");
  check_vehicle(c, sc.vehicle);
  check_sensors(c, sc);
  check_scene(c, sc.scene);
  check_mission(c, sc);
  check_faults(c, sc);
  return c.err;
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
