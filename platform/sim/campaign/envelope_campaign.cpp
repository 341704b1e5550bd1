// campaign --variant envelope: the documented ranges (kRanges, the one place they are
// written), the fair draws made from them, and the summary's bins.
#include "envelope_campaign.hpp"

#include <dirent.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "campaign_stats.hpp"
#include "plots.hpp"
#include "rng.hpp"

namespace campaign {

namespace {

// ---- the ranges ----

// Texture choices drawn for the looks (index = the drawn value).
constexpr const char* kSurfaceKinds[] = {"carpet", "gravel", "paper", "checker", "photo"};

const EnvelopeRange kRanges[] = {
    // platform
    {"platform_side_x_m", "platform", 0.18, 0.80, "m", "platform top side along its x axis"},
    {"platform_side_y_m", "platform", 0.18, 0.80, "m", "platform top side along its y axis"},
    {"platform_height_m", "platform", 0.05, 0.50, "m", "platform height (standing on the floor)"},
    {"platform_yaw_deg", "platform", 0.0, 360.0, "deg", "platform x axis from world x"},
    {"distractor_count", "platform", 0, 2, "", "other boxes near the platform (not the target; count)"},
    {"distractor_side_m", "platform", 0.15, 0.60, "m", "each distractor's footprint sides (each drawn)"},
    {"distractor_height_m", "platform", 0.05, 0.50, "m", "each distractor's height"},
    {"distractor_gap_m", "platform", 0.30, 1.20, "m", "gap between a distractor's and the platform's circumscribed circles"},
    // looks
    {"floor_texture", "looks", 0, 4, "", "floor: carpet, gravel, paper, checker, photo (index)"},
    {"top_texture", "looks", 0, 4, "", "platform top: carpet, gravel, paper, checker, photo (index)"},
    {"side_texture", "looks", 0, 4, "", "platform sides and distractors: same kinds (index)"},
    {"wall_texture", "looks", 0, 4, "", "ingress wall: same kinds (index)"},
    {"texture_mean_dn", "looks", 80.0, 180.0, "DN", "mean brightness of each procedural texture"},
    {"texture_contrast", "looks", 0.6, 1.2, "", "contrast of each texture"},
    {"photo_texel_m", "looks", 0.001, 0.004, "m", "size of one photograph pixel on the surface"},
    {"light_elevation_deg", "looks", 30.0, 90.0, "deg", "direction to the light above the horizon"},
    {"light_azimuth_deg", "looks", 0.0, 360.0, "deg", "direction to the light from world x"},
    {"ambient", "looks", 0.2, 0.7, "", "ambient share of the shading"},
    {"exposure_step_count", "looks", 0, 2, "", "exposure steps during the flight (count)"},
    {"exposure_step_t_s", "looks", 5.0, 60.0, "s", "time of each step"},
    {"exposure_step_factor", "looks", 0.6, 1.6, "", "exposure after each step over the nominal"},
    // calibration: what the flight camera table believes against the true camera
    {"fx_error_frac", "calibration", -0.01, 0.01, "", "flight fx = true fx x (1 + this)"},
    {"fy_error_frac", "calibration", -0.01, 0.01, "", "flight fy = true fy x (1 + this)"},
    {"cx_error_px", "calibration", -4.0, 4.0, "px", "flight cx - true cx"},
    {"cy_error_px", "calibration", -4.0, 4.0, "px", "flight cy - true cy"},
    {"k1_error", "calibration", -0.02, 0.02, "", "flight k1 - true k1"},
    {"mount_roll_error_deg", "calibration", -1.0, 1.0, "deg", "believed mount rotation error, body x"},
    {"mount_pitch_error_deg", "calibration", -1.0, 1.0, "deg", "believed mount rotation error, body y"},
    {"mount_yaw_error_deg", "calibration", -1.0, 1.0, "deg", "believed mount rotation error, body z"},
    {"lever_arm_x_error_m", "calibration", -0.01, 0.01, "m", "flight lever arm - true, body x"},
    {"lever_arm_y_error_m", "calibration", -0.01, 0.01, "m", "flight lever arm - true, body y"},
    {"lever_arm_z_error_m", "calibration", -0.01, 0.01, "m", "flight lever arm - true, body z"},
    // vehicle (the flight tables keep their nominal vehicle)
    {"mass_scale", "vehicle", 0.85, 1.15, "", "vehicle mass over the nominal"},
    {"motor_tau_s", "vehicle", 0.02, 0.06, "s", "rotor thrust lag"},
    {"max_thrust_scale", "vehicle", 0.90, 1.10, "", "rotor maximum thrust over the nominal"},
    {"drag_scale", "vehicle", 0.5, 2.0, "", "translational and rotational drag over the nominal"},
    {"pose_latency_ms", "vehicle", 5.0, 30.0, "ms", "motion-capture delivery delay"},
    // hints
    {"search_center_offset_m", "hints", 0.0, 1.0, "m", "landing: search centre hint from the platform centre"},
    {"search_center_offset_dir_deg", "hints", 0.0, 360.0, "deg", "landing: direction of that offset"},
    {"wall_yaw_from_heading_deg", "hints", -30.0, 30.0, "deg", "ingress: wall normal from the heading hint"},
    {"takeoff_alt_hint_error_m", "hints", -0.5, 0.5, "m",
     "ingress: take-off altitude hint - opening centre height (the hint stays >= 0.3 m)"},
    // ingress scene
    {"opening_width_m", "ingress", 0.45, 1.0, "m", "opening width (0.54 m fits the vehicle with margin)"},
    {"opening_height_m", "ingress", 0.45, 1.0, "m", "opening height"},
    {"opening_center_height_m", "ingress", 0.6, 1.8, "m", "opening centre above the floor"},
    {"room_depth_m", "ingress", 0.8, 4.0, "m", "room behind the wall, wall to back wall"},
    {"crate_count", "ingress", 0, 2, "", "crates in the room, outside the pass corridor (count)"},
    {"crate_side_m", "ingress", 0.3, 0.6, "m", "each crate's footprint sides"},
    {"crate_height_m", "ingress", 0.3, 1.2, "m", "each crate's height"},
};
constexpr std::size_t kRangeCount = sizeof kRanges / sizeof kRanges[0];

const EnvelopeRange* find_range(const char* key) {
  for (const EnvelopeRange& r : kRanges)
    if (std::strcmp(r.key, key) == 0) return &r;
  return nullptr;
}

// Fairness margins (what "fair" means for a draw).
constexpr double kGearMarginM = 0.015;       // each side between the gear and the top's edge
constexpr double kStartClearanceM = 0.30;    // a box's circle from the vehicle's body at the start
constexpr double kHintPreferenceM = 0.3;     // a distractor the gear fits: this much farther from the hint
constexpr double kSearchViewM = 0.5;         // the down camera's half view across a lane (1.5 m up)
constexpr double kCorridorMarginM = 0.10;    // crates: beyond the body sphere either side of the pass
constexpr double kRoomWallMarginM = 0.10;    // crates: from the room's walls
constexpr double kMinHintAltitudeM = 0.3;    // the take-off hint the vehicle is asked to fly
constexpr int kMaxTries = 32;
constexpr double kNominalRoomDepthM = 2.5;   // a base scene without a room_back wall                // redraws of one element before the draw gives up

// The stream of envelope draws of one run (independent of the nominal campaign's draws).
constexpr std::uint64_t kEnvelopeStream = 0xE17E10BEull;

class Drawer {
 public:
  Drawer(std::uint64_t seed, int index, std::vector<sil::DrawnValue>& out)
      : rng_(sim::stream_seed(seed * 1000003ull + static_cast<std::uint64_t>(index), kEnvelopeStream)), out_(out) {}
  // A uniform draw from the named range, recorded under its key.
  double uniform(const char* key) { return uniform_as(key, key); }
  // The same, recorded under another key (a range drawn once per element: "top_contrast").
  double uniform_as(const char* range_key, const std::string& record_key) {
    const EnvelopeRange* r = find_range(range_key);
    if (r == nullptr) {
      std::fprintf(stderr, "campaign: envelope range %s is not in the table\n", range_key);
      return 0.0;
    }
    const double v = rng_.uniform(r->lo, r->hi);
    record(record_key, v, "");
    return v;
  }
  // An integer in [lo, hi] of the named range, recorded under record_key.
  int count_as(const char* range_key, const std::string& record_key) {
    const EnvelopeRange* r = find_range(range_key);
    if (r == nullptr) {
      std::fprintf(stderr, "campaign: envelope range %s is not in the table\n", range_key);
      return 0;
    }
    const int lo = static_cast<int>(r->lo), hi = static_cast<int>(r->hi);
    const int v = std::min(hi, lo + static_cast<int>(rng_.uniform() * (hi - lo + 1)));
    record(record_key, v, "");
    return v;
  }
  int count(const char* key) { return count_as(key, key); }
  double raw(double lo, double hi) { return rng_.uniform(lo, hi); }
  void record(const std::string& key, double v, const std::string& text) {
    for (sil::DrawnValue& d : out_) {
      if (d.key == key) {
        // Redrawn (the earlier value was not fair): the value flown stands.
        d.value = v;
        d.text = text;
        return;
      }
    }
    out_.push_back({key, v, text});
  }

 private:
  sim::Rng rng_;
  std::vector<sil::DrawnValue>& out_;
};

double value_of(const std::vector<sil::DrawnValue>& d, const char* key, bool& found) {
  for (const sil::DrawnValue& v : d) {
    if (v.key == key) {
      found = true;
      return v.value;
    }
  }
  found = false;
  return 0.0;
}

// ---- looks ----

// A surface's texture: the kind from range kind_key, the rest drawn per surface and recorded
// under the surface's name (floor, top, side, wall, distractor0, ...).
void draw_texture(Drawer& dr, const char* kind_key, const std::string& surface, const EnvelopeOptions& o,
                  sim::TextureSpec& t) {
  int kind = dr.count_as(kind_key, surface + "_texture");
  if (std::strcmp(kSurfaceKinds[kind], "photo") == 0 && o.photos.empty()) kind = 0;  // no photographs given
  dr.record(surface + "_texture", kind, kSurfaceKinds[kind]);
  t.contrast = dr.uniform_as("texture_contrast", surface + "_contrast");
  if (std::strcmp(kSurfaceKinds[kind], "photo") == 0) {
    const std::size_t i = std::min(o.photos.size() - 1, static_cast<std::size_t>(dr.raw(0.0, 1.0) * o.photos.size()));
    t.kind = sim::TextureKind::kFile;
    t.file = o.photos[i];
    t.texel_m = dr.uniform_as("photo_texel_m", surface + "_texel_m");
    dr.record(surface + "_photo", static_cast<double>(i), t.file.substr(t.file.find_last_of('/') + 1));
    return;
  }
  sim::TextureKind k = sim::TextureKind::kCarpet;
  if (std::strcmp(kSurfaceKinds[kind], "gravel") == 0) k = sim::TextureKind::kGravel;
  if (std::strcmp(kSurfaceKinds[kind], "paper") == 0) k = sim::TextureKind::kPaper;
  if (std::strcmp(kSurfaceKinds[kind], "checker") == 0) k = sim::TextureKind::kChecker;
  t.kind = k;
  t.file.clear();
  t.mean_dn = dr.uniform_as("texture_mean_dn", surface + "_mean_dn");
  t.seed = static_cast<std::uint32_t>(dr.raw(0.0, 1e9));
}

void draw_light(Drawer& dr, sim::Scenario& sc) {
  const double el = dr.uniform("light_elevation_deg") * M_PI / 180.0;
  const double az = dr.uniform("light_azimuth_deg") * M_PI / 180.0;
  sc.scene.light_dir = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  sc.scene.ambient = dr.uniform("ambient");
  sc.camera.exposure_changes.clear();
  const int steps = dr.count("exposure_step_count");
  double t[2] = {0, 0};
  for (int i = 0; i < steps; ++i) t[i] = dr.uniform_as("exposure_step_t_s", "exposure_step" + std::to_string(i) + "_t_s");
  if (steps == 2 && t[1] < t[0]) std::swap(t[0], t[1]);
  for (int i = 0; i < steps; ++i) {
    sim::CameraSpec::ExposureChange c;
    c.t_s = t[i] + (i == 1 && t[1] == t[0] ? 0.1 : 0.0);
    c.exposure_us = sc.camera.exposure_us * dr.uniform_as("exposure_step_factor", "exposure_step" + std::to_string(i) + "_factor");
    sc.camera.exposure_changes.push_back(c);
  }
}

// ---- calibration and vehicle ----

void draw_calibration(Drawer& dr, sim::Scenario& sc) {
  sim::FlightCameraSpec& f = sc.flight_camera;
  f.fx_error_frac = dr.uniform("fx_error_frac");
  f.fy_error_frac = dr.uniform("fy_error_frac");
  f.cx_error_px = dr.uniform("cx_error_px");
  f.cy_error_px = dr.uniform("cy_error_px");
  f.k1_error = dr.uniform("k1_error");
  f.mount_error_rpy_deg = {dr.uniform("mount_roll_error_deg"), dr.uniform("mount_pitch_error_deg"),
                           dr.uniform("mount_yaw_error_deg")};
  f.lever_arm_error_m = {dr.uniform("lever_arm_x_error_m"), dr.uniform("lever_arm_y_error_m"),
                         dr.uniform("lever_arm_z_error_m")};
}

void draw_vehicle(Drawer& dr, sim::Scenario& sc) {
  sim::VehicleSpec& v = sc.vehicle;
  v.mass_kg *= dr.uniform("mass_scale");
  v.motor_tau_s = dr.uniform("motor_tau_s");
  v.motor_max_thrust_n *= dr.uniform("max_thrust_scale");
  const double drag = dr.uniform("drag_scale");
  v.drag_linear_n_per_mps *= drag;
  v.drag_rot_nm_per_radps *= drag;
  sc.pose.latency_ms = dr.uniform("pose_latency_ms");
}

// ---- landing scene ----

double circle_radius(const sim::BoxSpec& b) { return 0.5 * std::hypot(b.size_m[0], b.size_m[1]); }

double distance(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

// A box clear of the vehicle's body at its start position.
bool clear_of_start(const sim::Scenario& sc, const sim::BoxSpec& b) {
  return distance(b.center_xy_m, sc.vehicle.start_xy_m) >= circle_radius(b) + sc.vehicle.body_radius_m + kStartClearanceM;
}

// The gear (squared to the top before the drop) fits the top with kGearMarginM each side.
bool gear_fits(const sim::Scenario& sc, const sim::BoxSpec& b) {
  const double need = 2.0 * sc.vehicle.gear_half_width_m + 2.0 * kGearMarginM;
  return std::min(b.size_m[0], b.size_m[1]) >= need - 1e-9;
}

// The whole top lies inside the lawnmower's view: the search square plus the camera's half view.
bool inside_search(const sim::Scenario& sc, const sim::BoxSpec& b) {
  const double reach = sc.mission.search_radius_m + kSearchViewM - circle_radius(b);
  return std::fabs(b.center_xy_m[0] - sc.mission.search_center_xy_m[0]) <= reach &&
         std::fabs(b.center_xy_m[1] - sc.mission.search_center_xy_m[1]) <= reach;
}

bool draw_platform(Drawer& dr, sim::Scenario& sc, sim::BoxSpec& p) {
  for (int k = 0; k < kMaxTries; ++k) {
    p.size_m = {dr.uniform("platform_side_x_m"), dr.uniform("platform_side_y_m"), dr.uniform("platform_height_m")};
    p.yaw_deg = dr.uniform("platform_yaw_deg");
    if (gear_fits(sc, p) && clear_of_start(sc, p)) return true;
  }
  return false;
}

void draw_search_hint(Drawer& dr, sim::Scenario& sc, const sim::BoxSpec& p) {
  for (int k = 0; k < kMaxTries; ++k) {
    const double r = dr.uniform("search_center_offset_m");
    const double a = dr.uniform("search_center_offset_dir_deg") * M_PI / 180.0;
    sc.mission.search_center_xy_m = {p.center_xy_m[0] + r * std::cos(a), p.center_xy_m[1] + r * std::sin(a)};
    if (inside_search(sc, p)) return;
  }
  sc.mission.search_center_xy_m = p.center_xy_m;  // no offset kept the top in view: the hint is exact
  dr.record("search_center_offset_m", 0.0, "");
}

void draw_distractors(Drawer& dr, sim::Scenario& sc, const EnvelopeOptions& o, std::size_t target) {
  const int n = dr.count("distractor_count");
  int placed = 0;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kMaxTries; ++k) {
      sim::BoxSpec b;
      const std::string el = "distractor" + std::to_string(i);
      b.name = el;
      b.size_m = {dr.uniform_as("distractor_side_m", el + "_side_x_m"), dr.uniform_as("distractor_side_m", el + "_side_y_m"),
                  dr.uniform_as("distractor_height_m", el + "_height_m")};
      b.yaw_deg = dr.raw(0.0, 360.0);
      const sim::BoxSpec& p = sc.scene.boxes[target];
      const double gap = dr.uniform_as("distractor_gap_m", el + "_gap_m");
      const double a = dr.raw(0.0, 2.0 * M_PI);
      const double r = circle_radius(p) + circle_radius(b) + gap;
      b.center_xy_m = {p.center_xy_m[0] + r * std::cos(a), p.center_xy_m[1] + r * std::sin(a)};
      // Fair: clear of the start, of the target (the gap) and of every other box; one the gear
      // would fit on is farther from the search hint than the target, so the documented choice
      // (a candidate the gear fits, nearest the hint) names the target.
      bool clear = clear_of_start(sc, b);
      if (gear_fits(sc, b)) {
        clear = clear && distance(b.center_xy_m, sc.mission.search_center_xy_m) >=
                             distance(p.center_xy_m, sc.mission.search_center_xy_m) + kHintPreferenceM;
      }
      for (std::size_t j = 0; clear && j < sc.scene.boxes.size(); ++j) {
        if (j == target) continue;
        clear = distance(b.center_xy_m, sc.scene.boxes[j].center_xy_m) >=
                circle_radius(b) + circle_radius(sc.scene.boxes[j]) + find_range("distractor_gap_m")->lo;
      }
      if (!clear) continue;
      draw_texture(dr, "side_texture", el, o, b.top);
      b.side = b.top;
      b.side.seed = static_cast<std::uint32_t>(dr.raw(0.0, 1e9));
      dr.record(el + "_x_m", b.center_xy_m[0], "");
      dr.record(el + "_y_m", b.center_xy_m[1], "");
      sc.scene.boxes.push_back(b);
      ++placed;
      break;
    }
  }
  dr.record("distractor_count", placed, "");
}

// ---- ingress scene ----

struct WallFrame {
  double ax, ay;  // the wall's horizontal axis
  double fx, fy;  // into the room (away from the search side)
};

WallFrame wall_frame(const sim::Scenario& sc, const sim::WallSpec& w) {
  const double yaw = w.yaw_deg * M_PI / 180.0;
  const double nx = -std::sin(yaw), ny = std::cos(yaw);
  const double sx = sc.mission.search_center_xy_m[0] - w.center_xy_m[0];
  const double sy = sc.mission.search_center_xy_m[1] - w.center_xy_m[1];
  const double to_search = sx * nx + sy * ny >= 0 ? 1.0 : -1.0;
  return {std::cos(yaw), std::sin(yaw), -to_search * nx, -to_search * ny};
}

// The room behind the target wall: a back wall depth_m behind it and two side walls, with the
// textures the base scene's room walls had (the base room is replaced).
void build_room(sim::Scenario& sc, std::size_t wi, double depth_m) {
  std::vector<sim::WallSpec> others;
  for (std::size_t i = 0; i < sc.scene.walls.size(); ++i)
    if (i != wi) others.push_back(sc.scene.walls[i]);
  const sim::WallSpec front = sc.scene.walls[wi];
  const WallFrame f = wall_frame(sc, front);
  auto texture_of = [&](std::size_t i) { return i < others.size() ? others[i].texture : front.texture; };
  sim::WallSpec back = front, left = front, right = front;
  back.name = "room_back";
  back.openings.clear();
  back.texture = texture_of(0);
  back.center_xy_m = {front.center_xy_m[0] + depth_m * f.fx, front.center_xy_m[1] + depth_m * f.fy};
  for (int s = 0; s < 2; ++s) {
    sim::WallSpec& w = s == 0 ? left : right;
    const double side = s == 0 ? 1.0 : -1.0;
    w.name = s == 0 ? "room_left" : "room_right";
    w.openings.clear();
    w.texture = texture_of(1 + static_cast<std::size_t>(s));
    w.yaw_deg = front.yaw_deg + 90.0;
    w.width_m = depth_m;
    w.center_xy_m = {front.center_xy_m[0] + side * 0.5 * front.width_m * f.ax + 0.5 * depth_m * f.fx,
                     front.center_xy_m[1] + side * 0.5 * front.width_m * f.ay + 0.5 * depth_m * f.fy};
  }
  sc.scene.walls = {front, back, left, right};
}

// Crates in the room, outside the corridor the vehicle passes the opening in.
void draw_crates(Drawer& dr, sim::Scenario& sc, const sim::WallSpec& front, double depth_m) {
  sc.scene.boxes.clear();
  const WallFrame f = wall_frame(sc, front);
  const sim::OpeningSpec& o = front.openings[static_cast<std::size_t>(sc.mission.target_opening)];
  const int n = dr.count("crate_count");
  int placed = 0;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kMaxTries; ++k) {
      sim::BoxSpec b;
      const std::string el = "crate" + std::to_string(i);
      b.name = el;
      b.size_m = {dr.uniform_as("crate_side_m", el + "_side_x_m"), dr.uniform_as("crate_side_m", el + "_side_y_m"),
                  dr.uniform_as("crate_height_m", el + "_height_m")};
      b.yaw_deg = front.yaw_deg + dr.raw(-20.0, 20.0);
      const double r = circle_radius(b);
      const double d_lo = r + kRoomWallMarginM, d_hi = depth_m - r - kRoomWallMarginM;
      const double a_lim = 0.5 * front.width_m - r - kRoomWallMarginM;
      if (d_hi <= d_lo || a_lim <= 0) continue;
      const double d = dr.raw(d_lo, d_hi), a = dr.raw(-a_lim, a_lim);
      const double corridor = 0.5 * o.size_m[0] + sc.vehicle.body_radius_m + kCorridorMarginM + r;
      if (std::fabs(a - o.center_m[0]) < corridor) continue;
      b.center_xy_m = {front.center_xy_m[0] + a * f.ax + d * f.fx, front.center_xy_m[1] + a * f.ay + d * f.fy};
      bool clear = true;
      for (const sim::BoxSpec& c : sc.scene.boxes)
        clear = clear && distance(b.center_xy_m, c.center_xy_m) >= r + circle_radius(c) + kRoomWallMarginM;
      if (!clear) continue;
      b.top = sc.scene.floor;
      b.top.kind = sim::TextureKind::kPaper;
      b.top.file.clear();
      b.top.seed = static_cast<std::uint32_t>(dr.raw(0.0, 1e9));
      b.side = b.top;
      b.side.seed = static_cast<std::uint32_t>(dr.raw(0.0, 1e9));
      sc.scene.boxes.push_back(b);
      ++placed;
      break;
    }
  }
  dr.record("crate_count", placed, "");
}

// Wall yaw from the heading hint: the target wall turned about its centre.
void draw_wall_yaw(Drawer& dr, sim::Scenario& sc, sim::WallSpec& w) {
  const double heading_normal_deg = sc.mission.search_heading_deg + 90.0;  // the wall yaw facing the heading
  w.yaw_deg = heading_normal_deg + dr.uniform("wall_yaw_from_heading_deg");
}

void draw_takeoff_hint(Drawer& dr, sim::Scenario& sc, double opening_center_height_m) {
  const double hint = std::max(kMinHintAltitudeM, opening_center_height_m + dr.uniform("takeoff_alt_hint_error_m"));
  sc.mission.takeoff_altitude_m = hint;
  dr.record("takeoff_alt_hint_error_m", hint - opening_center_height_m, "");
}

bool validated(const RunSpec& rs) {
  const sim::ScenarioError e = sim::validate_scenario(rs.sc);
  if (!e.ok) std::fprintf(stderr, "campaign: envelope run %d: %s\n", rs.index, e.text().c_str());
  return e.ok;
}

}  // namespace

bool parse_envelope_slice(const std::string& text, EnvelopeSlice& out) {
  if (text == "all") out = EnvelopeSlice::kAll;
  else if (text == "calibration") out = EnvelopeSlice::kCalibration;
  else if (text == "hints") out = EnvelopeSlice::kHints;
  else return false;
  return true;
}

std::string envelope_variant_name(EnvelopeSlice s) {
  switch (s) {
    case EnvelopeSlice::kCalibration: return "envelope_calibration";
    case EnvelopeSlice::kHints: return "envelope_hints";
    case EnvelopeSlice::kAll: break;
  }
  return "envelope";
}

bool is_envelope_variant(const std::string& variant) { return variant.rfind("envelope", 0) == 0; }

std::size_t envelope_range_count() { return kRangeCount; }
const EnvelopeRange& envelope_range(std::size_t i) { return kRanges[i]; }

std::string envelope_ranges_markdown() {
  std::string t = "| group | drawn | from | to | unit | meaning |\n| --- | --- | --- | --- | --- | --- |\n";
  char b[64];
  for (const EnvelopeRange& r : kRanges) {
    t += std::string("| ") + r.group + " | `" + r.key + "` | ";
    std::snprintf(b, sizeof b, "%g | %g", r.lo, r.hi);
    t += std::string(b) + " | " + r.unit + " | " + r.meaning + " |\n";
  }
  return t;
}

std::vector<std::string> list_photos(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return out;
  for (dirent* e = readdir(d); e != nullptr; e = readdir(d)) {
    std::string n = e->d_name;
    std::string lower = n;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    auto ends = [&](const char* s) {
      const std::size_t k = std::strlen(s);
      return lower.size() > k && lower.compare(lower.size() - k, k, s) == 0;
    };
    if (ends(".jpg") || ends(".jpeg") || ends(".png")) out.push_back(dir + "/" + n);
  }
  closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

bool draw_envelope_landing(RunSpec& rs, const EnvelopeOptions& o) {
  sim::Scenario& sc = rs.sc;
  Drawer dr(o.seed, rs.index, rs.drawn);
  const int ti = sim::find_box(sc, sc.mission.target_box);
  if (ti < 0) return false;
  if (o.slice == EnvelopeSlice::kCalibration) {
    draw_calibration(dr, sc);
    return validated(rs);
  }
  if (o.slice == EnvelopeSlice::kHints) {
    draw_search_hint(dr, sc, sc.scene.boxes[static_cast<std::size_t>(ti)]);
    return validated(rs);
  }
  rs.kind = "env";
  sc.name = "landing_env_run" + std::to_string(rs.index);
  // The platform alone (the base scene's other boxes go), then its distractors.
  sim::BoxSpec p = sc.scene.boxes[static_cast<std::size_t>(ti)];
  sc.scene.boxes = {p};
  if (!draw_platform(dr, sc, sc.scene.boxes[0])) {
    std::fprintf(stderr, "campaign: envelope run %d: no fair platform in %d draws\n", rs.index, kMaxTries);
    return false;
  }
  draw_texture(dr, "top_texture", "top", o, sc.scene.boxes[0].top);
  draw_texture(dr, "side_texture", "side", o, sc.scene.boxes[0].side);
  draw_texture(dr, "floor_texture", "floor", o, sc.scene.floor);
  draw_search_hint(dr, sc, sc.scene.boxes[0]);
  draw_distractors(dr, sc, o, 0);
  draw_light(dr, sc);
  draw_calibration(dr, sc);
  draw_vehicle(dr, sc);
  return validated(rs);
}

bool draw_envelope_ingress(RunSpec& rs, const EnvelopeOptions& o) {
  sim::Scenario& sc = rs.sc;
  Drawer dr(o.seed, rs.index, rs.drawn);
  const int wi = sim::find_wall(sc, sc.mission.target_wall);
  if (wi < 0 || sc.scene.walls[static_cast<std::size_t>(wi)].openings.empty()) return false;
  const std::size_t w = static_cast<std::size_t>(wi);
  sim::OpeningSpec& op = sc.scene.walls[w].openings[static_cast<std::size_t>(sc.mission.target_opening)];
  if (o.slice == EnvelopeSlice::kCalibration) {
    draw_calibration(dr, sc);
    return validated(rs);
  }
  if (o.slice == EnvelopeSlice::kHints) {
    // The room and its crates turn with the wall; the room keeps the base scene's depth.
    const WallFrame before = wall_frame(sc, sc.scene.walls[w]);
    const sim::WallSpec base = sc.scene.walls[w];
    const int back = sim::find_wall(sc, "room_back");
    const double depth = back < 0 ? kNominalRoomDepthM
                                  : (sc.scene.walls[static_cast<std::size_t>(back)].center_xy_m[0] - base.center_xy_m[0]) * before.fx +
                                        (sc.scene.walls[static_cast<std::size_t>(back)].center_xy_m[1] - base.center_xy_m[1]) * before.fy;
    std::vector<std::array<double, 2>> in_room;  // each box: along the wall, into the room
    for (const sim::BoxSpec& b : sc.scene.boxes) {
      const double dx = b.center_xy_m[0] - base.center_xy_m[0], dy = b.center_xy_m[1] - base.center_xy_m[1];
      in_room.push_back({dx * before.ax + dy * before.ay, dx * before.fx + dy * before.fy});
    }
    draw_wall_yaw(dr, sc, sc.scene.walls[w]);
    draw_takeoff_hint(dr, sc, op.center_m[1]);
    const double turn_deg = sc.scene.walls[w].yaw_deg - base.yaw_deg;
    build_room(sc, w, depth);
    const WallFrame after = wall_frame(sc, sc.scene.walls[0]);
    for (std::size_t i = 0; i < sc.scene.boxes.size(); ++i) {
      sim::BoxSpec& b = sc.scene.boxes[i];
      b.center_xy_m = {base.center_xy_m[0] + in_room[i][0] * after.ax + in_room[i][1] * after.fx,
                       base.center_xy_m[1] + in_room[i][0] * after.ay + in_room[i][1] * after.fy};
      b.yaw_deg += turn_deg;
    }
    return validated(rs);
  }
  op.size_m = {dr.uniform("opening_width_m"), dr.uniform("opening_height_m")};
  op.center_m[1] = dr.uniform("opening_center_height_m");
  sim::WallSpec& front = sc.scene.walls[w];
  front.height_m = std::max(front.height_m, op.center_m[1] + 0.5 * op.size_m[1] + 0.3);
  draw_texture(dr, "wall_texture", "wall", o, front.texture);
  draw_texture(dr, "floor_texture", "floor", o, sc.scene.floor);
  draw_wall_yaw(dr, sc, front);
  draw_takeoff_hint(dr, sc, op.center_m[1]);
  const double depth = dr.uniform("room_depth_m");
  const sim::WallSpec front_copy = front;
  build_room(sc, w, depth);
  draw_crates(dr, sc, front_copy, depth);
  draw_light(dr, sc);
  draw_calibration(dr, sc);
  draw_vehicle(dr, sc);
  return validated(rs);
}

// ---- bins ----

namespace {

struct BinSpec {
  const char* name;
  const char* label;
  bool ingress;  // bins ingress runs (else landing runs)
  double lo, hi;
  int bins;
  bool (*value)(const std::vector<sil::DrawnValue>& d, double& v);
};

bool min_side(const std::vector<sil::DrawnValue>& d, double& v) {
  bool a = false, b = false;
  v = std::min(value_of(d, "platform_side_x_m", a), value_of(d, "platform_side_y_m", b));
  return a && b;
}
bool height(const std::vector<sil::DrawnValue>& d, double& v) {
  bool f = false;
  v = value_of(d, "platform_height_m", f);
  return f;
}
// Calibration error as one number: the root mean square of each term's share of its range
// (0: exact; 1: every term at its limit; a uniform draw gives about 0.58).
bool calibration_rms_share(const std::vector<sil::DrawnValue>& d, double& v) {
  int n = 0;
  double sum = 0;
  for (const EnvelopeRange& r : kRanges) {
    if (std::strcmp(r.group, "calibration") != 0) continue;
    bool f = false;
    const double x = value_of(d, r.key, f);
    if (!f) continue;
    const double share = std::fabs(x) / std::max(std::fabs(r.lo), std::fabs(r.hi));
    sum += share * share;
    ++n;
  }
  v = n > 0 ? std::sqrt(sum / n) : 0.0;
  return n > 0;
}
bool focal_error(const std::vector<sil::DrawnValue>& d, double& v) {
  bool a = false, b = false;
  v = std::max(std::fabs(value_of(d, "fx_error_frac", a)), std::fabs(value_of(d, "fy_error_frac", b)));
  return a && b;
}
bool mount_error(const std::vector<sil::DrawnValue>& d, double& v) {
  bool a = false, b = false, c = false;
  v = std::sqrt(std::pow(value_of(d, "mount_roll_error_deg", a), 2) + std::pow(value_of(d, "mount_pitch_error_deg", b), 2) +
                std::pow(value_of(d, "mount_yaw_error_deg", c), 2));
  return a && b && c;
}
bool search_offset(const std::vector<sil::DrawnValue>& d, double& v) {
  bool f = false;
  v = value_of(d, "search_center_offset_m", f);
  return f;
}
bool alt_hint(const std::vector<sil::DrawnValue>& d, double& v) {
  bool f = false;
  v = std::fabs(value_of(d, "takeoff_alt_hint_error_m", f));
  return f;
}
bool wall_yaw(const std::vector<sil::DrawnValue>& d, double& v) {
  bool f = false;
  v = std::fabs(value_of(d, "wall_yaw_from_heading_deg", f));
  return f;
}
bool opening_min(const std::vector<sil::DrawnValue>& d, double& v) {
  bool a = false, b = false;
  v = std::min(value_of(d, "opening_width_m", a), value_of(d, "opening_height_m", b));
  return a && b;
}

const BinSpec kBins[] = {
    {"platform_min_side_m", "platform: shorter top side [m]", false, 0.18, 0.80, 4, &min_side},
    {"platform_height_m", "platform height [m]", false, 0.05, 0.50, 3, &height},
    {"calibration_rms_share", "calibration error: rms share of the ranges", false, 0.0, 1.0, 4, &calibration_rms_share},
    {"focal_error_frac", "|fx|, |fy| error (larger)", false, 0.0, 0.01, 3, &focal_error},
    {"mount_error_deg", "mount error angle [deg]", false, 0.0, 1.8, 3, &mount_error},
    {"search_hint_offset_m", "search centre hint offset [m]", false, 0.0, 1.0, 3, &search_offset},
    {"ingress_calibration_rms_share", "ingress: calibration error, rms share", true, 0.0, 1.0, 4, &calibration_rms_share},
    {"ingress_mount_error_deg", "ingress: mount error angle [deg]", true, 0.0, 1.8, 3, &mount_error},
    {"takeoff_alt_hint_error_abs_m", "ingress: |take-off altitude hint error| [m]", true, 0.0, 0.5, 3, &alt_hint},
    {"wall_yaw_abs_deg", "ingress: |wall yaw from the heading hint| [deg]", true, 0.0, 30.0, 3, &wall_yaw},
    {"opening_min_side_m", "ingress: opening's shorter side [m]", true, 0.45, 1.0, 4, &opening_min},
};

struct BinCounts {
  int n = 0;
  int good = 0;        // landing: on target; ingress: a fitting opening passed or a small one refused
  int off_target = 0;  // landing
  int crashed = 0;     // landing
  int collided = 0;    // ingress
  std::vector<double> err;  // landing: touchdown lateral error; ingress: crossing offset
};

const double kNeedM = 0.54;  // the summary's fitting rule (campaign_main.cpp): vehicle + margins

double p95(const std::vector<double>& v) { return percentile(v, 0.95); }
std::string num(double v) { return json_number(v); }

}  // namespace

std::string envelope_bins(const std::vector<Result>& res, const std::string& out) {
  std::string js = "{";
  bool first_spec = true;
  for (const BinSpec& b : kBins) {
    std::vector<BinCounts> c(static_cast<std::size_t>(b.bins));
    for (const Result& r : res) {
      if (!r.ok || (r.rep.mission == "ingress") != b.ingress) continue;
      double v = 0;
      if (!b.value(r.rep.drawn, v)) continue;
      const int k = std::max(0, std::min(b.bins - 1, static_cast<int>((v - b.lo) / (b.hi - b.lo) * b.bins)));
      BinCounts& x = c[static_cast<std::size_t>(k)];
      ++x.n;
      const sil::SilReport& p = r.rep;
      if (b.ingress) {
        const bool fits = p.opening_width_true_m.ok() && p.opening_width_true_m.value >= kNeedM &&
                          p.opening_height_true_m.ok() && p.opening_height_true_m.value >= kNeedM;
        x.good += fits ? (p.passed_through && !p.collided) : p.outcome == "refused";
        x.collided += p.collided;
        if (p.wall_crossed && p.wall_crossing_along_m.ok() && p.wall_crossing_vertical_m.ok())
          x.err.push_back(std::fmax(std::fabs(p.wall_crossing_along_m.value), std::fabs(p.wall_crossing_vertical_m.value)));
      } else {
        x.good += p.outcome == "landed_on_target";
        x.off_target += p.outcome == "landed_off_target";
        x.crashed += p.outcome == "crashed";
        if (p.touchdown_lateral_err_m.ok()) x.err.push_back(p.touchdown_lateral_err_m.value);
      }
    }
    int total = 0;
    for (const BinCounts& x : c) total += x.n;
    if (total == 0) continue;
    js += std::string(first_spec ? "\n" : ",\n") + "    \"" + b.name + "\": [";
    first_spec = false;
    Series share{{}, {}, 200, 60, 60, true, false, b.ingress ? "share right (passed or refused)" : "share on target"};
    Series err{{}, {}, 40, 120, 40, true, true, b.ingress ? "crossing offset p95 [m]" : "touchdown error p95 [m]"};
    for (int k = 0; k < b.bins; ++k) {
      const BinCounts& x = c[static_cast<std::size_t>(k)];
      const double lo = b.lo + (b.hi - b.lo) * k / b.bins, hi = b.lo + (b.hi - b.lo) * (k + 1) / b.bins;
      js += std::string(k ? ", " : "") + "{\"lo\": " + num(lo) + ", \"hi\": " + num(hi) + ", \"n\": " + std::to_string(x.n);
      if (b.ingress) {
        js += ", \"right\": " + std::to_string(x.good) + ", \"collided\": " + std::to_string(x.collided) +
              ", \"crossing_offset_p95_m\": " + num(p95(x.err)) + "}";
      } else {
        js += ", \"on_target\": " + std::to_string(x.good) + ", \"off_target\": " + std::to_string(x.off_target) +
              ", \"crashed\": " + std::to_string(x.crashed) + ", \"touchdown_err_p95_m\": " + num(p95(x.err)) + "}";
      }
      if (x.n == 0) continue;
      share.x.push_back(0.5 * (lo + hi));
      share.y.push_back(static_cast<double>(x.good) / x.n);
      if (!x.err.empty()) {
        err.x.push_back(0.5 * (lo + hi));
        err.y.push_back(p95(x.err));
      }
    }
    js += "]";
    const bool ok = plot({std::string("Success by ") + b.label, b.label, "share of runs", false}, {share},
                         out + "/bins_" + b.name + "_success.png") &&
                    plot({std::string("Error by ") + b.label, b.label, b.ingress ? "m (p95)" : "m (p95)", false}, {err},
                         out + "/bins_" + b.name + "_error.png");
    if (!ok) std::fprintf(stderr, "campaign: bin plots for %s failed\n", b.name);
  }
  return js + (first_spec ? "}" : "\n  }");
}

}  // namespace campaign
