// Every scenario key, once: type (from the member), unit, range, meaning.
#include "scenario_schema.hpp"

#include <cmath>
#include <cstring>

namespace sim {
namespace schema {

namespace {
constexpr double kNoRange = 0.0;     // lo == hi: the key has no range of its own
constexpr double kU32Max = 4294967295.0;
constexpr double kSeedMax = 9.0e18;  // a non-negative 64-bit integer (TOML integers are signed)
}  // namespace

std::string show_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

void fail(ScenarioError& err, const std::string& key, const std::string& message) {
  if (!err.ok) return;
  err.ok = false;
  err.key = key;
  err.message = message;
}

std::string key_path(const std::string& path, const char* key) { return path.empty() ? key : path + "." + key; }

const fsw::TableImage* check_section_text(const fsw::TableSchema& schema, const std::string& text,
                                          const std::string& path, std::unique_ptr<fsw::Table>& keep,
                                          ScenarioError& err) {
  keep = std::make_unique<fsw::Table>(schema);
  const std::string source = path.empty() ? "scenario" : path;
  if (keep->load_string(text.c_str(), source.c_str()) != fsw::TableStatus::kOk) {
    const char* key = keep->last_error_key();
    fail(err, std::strcmp(key, "-") == 0 ? (path.empty() ? "(file)" : path) : key_path(path, key),
         keep->last_error_rule());
    return nullptr;
  }
  return &keep->pending_image();
}

bool parse_texture_kind(const std::string& s, TextureKind& k) {
  static const TextureKind kAll[] = {TextureKind::kPlain, TextureKind::kCarpet,  TextureKind::kGravel,
                                     TextureKind::kPaper, TextureKind::kChecker, TextureKind::kFile};
  for (TextureKind t : kAll) {
    if (s == to_string(t)) {
      k = t;
      return true;
    }
  }
  return false;
}

bool parse_mount(const std::string& s, MountKind& k) {
  static const MountKind kAll[] = {MountKind::kDown, MountKind::kForward, MountKind::kCustom};
  for (MountKind m : kAll) {
    if (s == to_string(m)) {
      k = m;
      return true;
    }
  }
  return false;
}

bool parse_mission_kind(const std::string& s, MissionKind& k) {
  if (s == to_string(MissionKind::kLanding)) k = MissionKind::kLanding;
  else if (s == to_string(MissionKind::kIngress)) k = MissionKind::kIngress;
  else return false;
  return true;
}

namespace {
const char* name_of(TextureKind k) { return to_string(k); }
const char* name_of_mount(MountKind k) { return to_string(k); }
const char* name_of_mission(MissionKind k) { return to_string(k); }
const char* name_of_fault(FaultKind k) { return to_string(k); }
}  // namespace

const Section<Scenario>& scenario_section() {
  using S = Scenario;
  static const Section<S> s("scenario", "run name, seed and length", {
      field<&S::name>("name", "", kNoRange, kNoRange, "run name (reports); must not be empty"),
      field<&S::seed>("seed", "", 0.0, kSeedMax,
                      "every random stream (noise, gusts, dropouts, procedural textures) derives from it"),
      field<&S::duration_s>("duration_s", "s", 0.1, 3600.0, "longest run the SIL harness simulates"),
  });
  return s;
}

const Section<VehicleSpec>& vehicle_section() {
  using S = VehicleSpec;
  static const Section<S> s("vehicle", "the aircraft: physics, not flight software", {
      field<&S::start_xy_m>("start_xy_m", "m", -50.0, 50.0, "start position of the centre of mass, world x/y"),
      field<&S::start_height_m>("start_height_m", "m", 0.0, 20.0,
                                "height of the feet above the floor at start (0 = standing on the floor); "
                                "must not start inside a box"),
      field<&S::start_yaw_deg>("start_yaw_deg", "deg", -360.0, 360.0, "start heading"),
      field<&S::start_armed>("start_armed", "", kNoRange, kNoRange,
                             "motors armed at t = 0; with start_height_m > 0 the run starts in hover"),
      field<&S::mass_kg>("mass_kg", "kg", 0.1, 10.0, "mass"),
      field<&S::inertia_kgm2>("inertia_kgm2", "kg m^2", 1e-5, 1.0, "principal inertia (body x, y, z)"),
      field<&S::arm_length_m>("arm_length_m", "m", 0.02, 1.0, "centre to rotor axis (X configuration)"),
      field<&S::gear_half_width_m>("gear_half_width_m", "m", 0.01, 0.5, "feet at (+-w, +-w) in body x/y"),
      field<&S::gear_height_m>("gear_height_m", "m", 0.0, 0.5, "feet this far below the centre of mass"),
      field<&S::body_radius_m>("body_radius_m", "m", 0.01, 1.0,
                               "collision sphere (rotor tips) against walls and box sides"),
      field<&S::motor_tau_s>("motor_tau_s", "s", 0.002, 1.0, "rotor thrust first-order lag"),
      field<&S::motor_spindown_tau_s>("motor_spindown_tau_s", "s", 0.002, 5.0,
                                      "lag after the kill line is cut (free-wheeling)"),
      field<&S::motor_max_thrust_n>("motor_max_thrust_n", "N", 0.1, 100.0,
                                    "per rotor; 4 x max must exceed 1.1 x weight"),
      field<&S::yaw_torque_per_thrust_m>("yaw_torque_per_thrust_m", "m", 0.0, 0.2, "rotor drag torque / thrust"),
      field<&S::drag_linear_n_per_mps>("drag_linear_n_per_mps", "N/(m/s)", 0.0, 10.0,
                                       "translational drag against the air (wind-relative)"),
      field<&S::drag_rot_nm_per_radps>("drag_rot_nm_per_radps", "N m/(rad/s)", 0.0, 1.0, "rotational drag"),
      field<&S::max_tilt_deg>("max_tilt_deg", "deg", 1.0, 60.0, "the inner loop clamps roll/pitch setpoints to this"),
      field<&S::att_natural_freq_radps>("att_natural_freq_radps", "rad/s", 1.0, 60.0,
                                        "inner loop roll/pitch natural frequency"),
      field<&S::att_damping>("att_damping", "", 0.1, 3.0, "inner loop roll/pitch damping ratio"),
      field<&S::yaw_natural_freq_radps>("yaw_natural_freq_radps", "rad/s", 0.5, 30.0,
                                        "inner loop yaw natural frequency"),
  });
  return s;
}

const Section<ContactSpec>& contact_section() {
  using S = ContactSpec;
  static const Section<S> s("contact", "feet and body contact", {
      field<&S::stiffness_n_per_m>("stiffness_n_per_m", "N/m", 100.0, 50000.0, "per-foot normal spring"),
      field<&S::damping_ns_per_m>("damping_ns_per_m", "N s/m", 0.0, 1000.0, "per-foot normal damper"),
      field<&S::friction>("friction", "", 0.0, 2.0, "Coulomb coefficient, feet against floor and boxes"),
      field<&S::wall_stiffness_n_per_m>("wall_stiffness_n_per_m", "N/m", 0.0, 50000.0,
                                        "body sphere against walls and box sides"),
      field<&S::substeps>("substeps", "", 1.0, 16.0, "physics sub-steps per 1 ms step (stiff contact)"),
  });
  return s;
}

const Section<CameraSpec>& camera_section() {
  using S = CameraSpec;
  static const Section<S> s("camera", "the camera and its mount", {
      field<&S::present>("present", "", kNoRange, kNoRange,
                         "false: the camera device reports kNotOpen (missing-camera tests)"),
      choice<&S::mount, &parse_mount, &name_of_mount>(
          "mount", "down, forward, custom",
          "down: z_c = -z_b, x_c = -y_b, y_c = -x_b; forward: z_c = x_b, x_c = -y_b, y_c = -z_b; "
          "custom: rotation_cb"),
      field<&S::rotation_cb>("rotation_cb", "", -1.0, 1.0,
                             "custom mount: camera-to-body rotation, 9 numbers row-major; must be a proper rotation"),
      field<&S::lever_arm_m>("lever_arm_m", "m", -1.0, 1.0, "camera centre in the body frame"),
      field<&S::width_px>("width_px", "px", 16.0, 4096.0, "image width (8-bit mono)"),
      field<&S::height_px>("height_px", "px", 16.0, 4096.0, "image height"),
      field<&S::fx_px>("fx_px", "px", 10.0, 20000.0, "focal length, x"),
      field<&S::fy_px>("fy_px", "px", 10.0, 20000.0, "focal length, y"),
      field<&S::cx_px>("cx_px", "px", 0.0, 4095.0,
                       "principal point x (origin at the centre of the top-left pixel); inside the image"),
      field<&S::cy_px>("cy_px", "px", 0.0, 4095.0, "principal point y; inside the image"),
      field<&S::k1>("k1", "", -1.0, 1.0, "radial distortion: x_d = x (1 + k1 r^2 + k2 r^4), OpenCV convention"),
      field<&S::k2>("k2", "", -1.0, 1.0, "radial distortion, r^4 term"),
      field<&S::rate_hz>("rate_hz", "Hz", 0.1, 200.0, "frame rate; frame times are multiples of the period from t = 0"),
      field<&S::exposure_us>("exposure_us", "us", 10.0, 100000.0,
                             "nominal exposure; image brightness scales with exposure / this"),
      field<&S::gain>("gain", "", 0.01, 16.0, "sensor gain"),
      field<&S::noise_dn>("noise_dn", "DN", 0.0, 50.0, "Gaussian read noise sigma, digital numbers"),
      field<&S::drop_probability>("drop_probability", "", 0.0, 1.0,
                                  "a frame is lost (its sequence number is skipped)"),
  });
  return s;
}

const Section<CameraSpec::ExposureChange>& exposure_change_section() {
  using S = CameraSpec::ExposureChange;
  static const Section<S> s("camera.exposure_change", "exposure steps (auto-exposure changes)", {
      field<&S::t_s>("t_s", "s", kNoRange, kNoRange, "from this time on (>= 0, increasing from one step to the next)"),
      field<&S::exposure_us>("exposure_us", "us", 10.0, 100000.0, "frames use this exposure"),
  });
  return s;
}

const Section<FlightCameraSpec>& flight_camera_section() {
  using S = FlightCameraSpec;
  static const Section<S> s("flight_camera",
                            "the calibration the flight camera table carries, as errors against [camera]", {
      field<&S::fx_error_frac>("fx_error_frac", "", -0.2, 0.2, "flight fx = camera.fx_px x (1 + this)"),
      field<&S::fy_error_frac>("fy_error_frac", "", -0.2, 0.2, "flight fy = camera.fy_px x (1 + this)"),
      field<&S::cx_error_px>("cx_error_px", "px", -100.0, 100.0,
                             "flight cx = camera.cx_px + this; the sum stays inside the image"),
      field<&S::cy_error_px>("cy_error_px", "px", -100.0, 100.0,
                             "flight cy = camera.cy_px + this; the sum stays inside the image"),
      field<&S::k1_error>("k1_error", "", -0.5, 0.5, "flight k1 = camera.k1 + this; the sum stays in [-1, 1]"),
      field<&S::mount_error_rpy_deg>("mount_error_rpy_deg", "deg", -10.0, 10.0,
                                     "believed camera-to-body rotation = R(roll, pitch, yaw; ZYX, body frame) "
                                     "x the true one"),
      field<&S::lever_arm_error_m>("lever_arm_error_m", "m", -0.2, 0.2, "flight lever arm = camera.lever_arm_m + this"),
  });
  return s;
}

const Section<PoseSpec>& pose_section() {
  using S = PoseSpec;
  static const Section<S> s("pose", "motion-capture stand-in", {
      field<&S::rate_hz>("rate_hz", "Hz", 1.0, 1000.0, "sample rate (sample times are on the 1 ms physics grid)"),
      field<&S::latency_ms>("latency_ms", "ms", 0.0, 500.0,
                            "delivery delay after the time of validity; latency x rate < 60 samples"),
      field<&S::position_noise_m>("position_noise_m", "m", 0.0, 1.0, "Gaussian sigma per axis"),
      field<&S::attitude_noise_rad>("attitude_noise_rad", "rad", 0.0, 0.5, "small-rotation noise sigma per axis"),
      field<&S::dropout_probability>("dropout_probability", "", 0.0, 1.0,
                                     "a sample never arrives (frame numbers skip)"),
  });
  return s;
}

const Section<ImuSpec>& imu_section() {
  using S = ImuSpec;
  static const Section<S> s("imu", "accelerometer and gyro", {
      field<&S::rate_hz>("rate_hz", "Hz", 500.0, 1000.0, "sample rate; must divide the 1 kHz physics rate (500 or 1000)"),
      field<&S::accel_noise_mps2>("accel_noise_mps2", "m/s^2", 0.0, 10.0, "white noise sigma per axis"),
      field<&S::accel_bias_mps2>("accel_bias_mps2", "m/s^2", 0.0, 5.0,
                                 "sigma of the per-run constant bias (drawn from the seed)"),
      field<&S::vibration_mps2>("vibration_mps2", "m/s^2", 0.0, 50.0,
                                "motor vibration amplitude at hover (scales with thrust; lines at the rotor rates)"),
      field<&S::gyro>("gyro", "", kNoRange, kNoRange, "also report angular rate"),
      field<&S::gyro_noise_radps>("gyro_noise_radps", "rad/s", 0.0, 1.0, "gyro white noise sigma"),
  });
  return s;
}

const Section<RangeSpec>& range_section() {
  using S = RangeSpec;
  static const Section<S> s("range", "downward range sensor (ray-cast against floor and boxes)", {
      field<&S::present>("present", "", kNoRange, kNoRange, "false: the range device reports kNotOpen"),
      field<&S::rate_hz>("rate_hz", "Hz", 1.0, 200.0, "sample rate"),
      field<&S::noise_m>("noise_m", "m", 0.0, 1.0, "white noise sigma"),
      field<&S::noise_per_m>("noise_per_m", "m/m", 0.0, 0.2, "extra noise sigma per metre of range"),
      field<&S::max_range_m>("max_range_m", "m", 0.1, 100.0,
                             "first surface farther along the beam than this: the sample is out of range"),
      field<&S::min_range_m>("min_range_m", "m", 0.0, 1.0, "nearer than this (dead zone): out of range"),
      field<&S::dropout_probability>("dropout_probability", "", 0.0, 1.0, "chance a due sample is lost"),
      field<&S::offset_b_m>("offset_b_m", "m", -0.5, 0.5,
                            "sensor position in the body frame (FLU); the beam points along -z body"),
  });
  return s;
}

const Section<BaroSpec>& baro_section() {
  using S = BaroSpec;
  static const Section<S> s("baro", "barometric altimeter", {
      field<&S::present>("present", "", kNoRange, kNoRange, "false: the barometer device reports kNotOpen"),
      field<&S::rate_hz>("rate_hz", "Hz", 1.0, 200.0, "sample rate"),
      field<&S::noise_m>("noise_m", "m", 0.0, 10.0, "white noise sigma of the altitude"),
      field<&S::drift_m_per_sqrt_s>("drift_m_per_sqrt_s", "m/sqrt(s)", 0.0, 1.0,
                                    "random-walk drift of the altitude reading (weather, temperature)"),
      field<&S::offset_m>("offset_m", "m", -1000.0, 1000.0, "altitude reading at floor level at t = 0"),
      field<&S::dropout_probability>("dropout_probability", "", 0.0, 1.0, "chance a due sample is lost"),
  });
  return s;
}

const Section<WindSpec>& wind_section() {
  using S = WindSpec;
  static const Section<S> s("wind", "steady wind and gusts", {
      field<&S::mean_mps>("mean_mps", "m/s", -20.0, 20.0, "steady wind, world frame"),
      field<&S::gust_sigma_mps>("gust_sigma_mps", "m/s", 0.0, 10.0,
                                "gust standard deviation (Gauss-Markov; vertical at 1/3)"),
      field<&S::gust_tau_s>("gust_tau_s", "s", 0.05, 100.0, "gust correlation time"),
  });
  return s;
}

const Section<SceneSpec>& scene_section() {
  using S = SceneSpec;
  static const Section<S> s("scene", "floor, light, boxes and walls", {
      field<&S::floor_half_size_m>("floor_half_size_m", "m", 1.0, 500.0,
                                   "the floor is a square of this half size around the origin"),
      field<&S::background_dn>("background_dn", "DN", 0.0, 255.0, "brightness where a ray hits nothing"),
      field<&S::light_dir>("light_dir", "", kNoRange, kNoRange,
                           "direction to the light (shading: ambient + (1 - ambient) max(0, n.l)); not zero"),
      field<&S::ambient>("ambient", "", 0.0, 1.0, "ambient share of the shading"),
  });
  return s;
}

const Section<TextureSpec>& texture_section() {
  using S = TextureSpec;
  static const Section<S> s("texture", "a surface texture (floor, box top and side, wall)", {
      choice<&S::kind, &parse_texture_kind, &name_of>(
          "kind", "plain, carpet, gravel, paper, checker, file",
          "procedural kinds have blob and corner structure at several scales; file loads an image"),
      field<&S::file>("file", "", kNoRange, kNoRange,
                      "image file (OpenCV-readable, converted to grey, resized to power-of-two sides); "
                      "must exist; file alone implies kind = \"file\""),
      field<&S::texel_m>("texel_m", "m", 1e-4, 0.1, "size of one texel on the surface; the texture repeats"),
      field<&S::size_px>("size_px", "px", 64.0, 4096.0, "procedural texture side; a power of two"),
      field<&S::mean_dn>("mean_dn", "DN", 0.0, 255.0, "mean brightness"),
      field<&S::contrast>("contrast", "", 0.0, 4.0,
                          "procedural: 40 DN standard deviation per unit; file: scales about the image mean"),
      field<&S::seed>("seed", "", 0.0, kU32Max,
                      "mixed with the scenario seed and the surface index: two surfaces never look alike"),
      field<&S::checker_m>("checker_m", "m", 1e-3, 10.0, "checker square side"),
  });
  return s;
}

const Section<BoxSpec>& box_section() {
  using S = BoxSpec;
  static const Section<S> s("scene.boxes", "a box (platform, crate); at most 8, not overlapping", {
      field<&S::name>("name", "", kNoRange, kNoRange, "referenced by mission.target_box; required, unique"),
      field<&S::size_m>("size_m", "m", 0.01, 20.0, "x, y (box frame) and height"),
      field<&S::center_xy_m>("center_xy_m", "m", kNoRange, kNoRange, "centre of the footprint; on the floor"),
      field<&S::base_z_m>("base_z_m", "m", 0.0, 20.0, "height of the bottom face"),
      field<&S::yaw_deg>("yaw_deg", "deg", -360.0, 360.0, "box x axis from world x"),
  });
  return s;
}

const Section<WallSpec>& wall_section() {
  using S = WallSpec;
  static const Section<S> s("scene.walls", "a wall; at most 8", {
      field<&S::name>("name", "", kNoRange, kNoRange, "referenced by mission.target_wall; required, unique"),
      field<&S::center_xy_m>("center_xy_m", "m", kNoRange, kNoRange, "centre of the wall's footprint"),
      field<&S::yaw_deg>("yaw_deg", "deg", -360.0, 360.0, "direction of the wall's horizontal axis"),
      field<&S::width_m>("width_m", "m", 0.05, 100.0, "width"),
      field<&S::height_m>("height_m", "m", 0.05, 50.0, "height"),
      field<&S::base_z_m>("base_z_m", "m", 0.0, 50.0, "bottom edge height"),
  });
  return s;
}

const Section<OpeningSpec>& opening_section() {
  using S = OpeningSpec;
  static const Section<S> s("scene.walls.openings", "a rectangular opening; at most 4 per wall", {
      field<&S::center_m>("center_m", "m", kNoRange, kNoRange,
                          "[along the wall's axis from its centre, height above the floor]; inside the wall"),
      field<&S::size_m>("size_m", "m", kNoRange, kNoRange,
                        "[width, height]; > 0, smaller than the wall, not overlapping another opening"),
  });
  return s;
}

const Section<MissionSpec>& mission_section() {
  using S = MissionSpec;
  static const Section<S> s("mission", "scene facts and hints the autonomy may read", {
      choice<&S::kind, &parse_mission_kind, &name_of_mission>("kind", "landing, ingress", "what the run is scored on"),
      field<&S::target_box>("target_box", "", kNoRange, kNoRange, "landing: the platform to land on (a box name)"),
      field<&S::target_wall>("target_wall", "", kNoRange, kNoRange, "ingress: the wall to pass (a wall name)"),
      field<&S::target_opening>("target_opening", "", 0.0, static_cast<double>(kMaxOpenings - 1),
                                "ingress: index into the wall's openings (0 if it has none)"),
      field<&S::takeoff_altitude_m>("takeoff_altitude_m", "m", 0.2, 10.0,
                                    "hint: altitude to climb to before the search"),
      field<&S::search_center_xy_m>("search_center_xy_m", "m", kNoRange, kNoRange, "hint: where the target is expected"),
      field<&S::search_radius_m>("search_radius_m", "m", 0.0, 50.0, "hint: how far from the centre to search"),
      field<&S::search_heading_deg>("search_heading_deg", "deg", -360.0, 360.0,
                                    "hint: heading to face while searching (ingress: toward the wall)"),
  });
  return s;
}

const Section<FaultSpec>& fault_section() {
  using S = FaultSpec;
  static const Section<S> s("faults", "a fault injected on a schedule (at most 8; docs/safety.md)", {
      choice<&S::kind, &parse_fault_kind, &name_of_fault>(
          "kind",
          "pose_loss, imu_loss, link_loss, pose_jump, camera_stall, camera_loss, frames_late, accel_saturation, "
          "attitude_link_loss, vision_hang, vision_throw, table_activation",
          "what fails (link_loss: pose and IMU together)"),
      field<&S::at_s>("at_s", "s", -1.0, 86400.0, "starts at this time (-1: at at_phase instead)"),
      field<&S::at_phase>("at_phase", "", kNoRange, kNoRange,
                          "starts when autonomy first enters this phase (a mode name, e.g. \"refinement\")"),
      field<&S::duration_s>("duration_s", "s", 0.0, 86400.0, "lasts this long (0: for ever)"),
      field<&S::jump_m>("jump_m", "m", -10.0, 10.0, "pose_jump: offset of the delivered positions along world x"),
      field<&S::late_ms>("late_ms", "ms", 1.0, 5000.0, "frames_late: a frame is delivered this long after its exposure"),
      field<&S::saturation_mps2>("saturation_mps2", "m/s^2", 1.0, 200.0,
                                 "accel_saturation: accelerometer axes clip at +- this"),
      field<&S::camera>("camera", "", kNoRange, kNoRange, "link_loss: the camera link is cut as well"),
      field<&S::table>("table", "", kNoRange, kNoRange,
                       "table_activation: \"control\" or \"autonomy\", activated changed mid-flight"),
  });
  return s;
}

}  // namespace schema
}  // namespace sim
