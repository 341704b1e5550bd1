// Scenario: every fact about the simulated world (vehicle, sensors, scene, mission target).
//
// Loaded from TOML under tables/scenarios/ (keys documented in docs/scenarios.md) or built in
// code (the campaign tool perturbs a loaded scenario). validate_scenario() is the single gate:
// World::init and Renderer::init refuse a scenario that does not pass it. Loading happens at
// start-up only; nothing here is on the scheduled path.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "faults.hpp"

namespace sim {

// A texture is procedural (drawn from the scenario seed plus its own seed) or an image file.
enum class TextureKind : std::uint8_t { kPlain, kCarpet, kGravel, kPaper, kChecker, kFile };

struct TextureSpec {
  TextureKind kind = TextureKind::kCarpet;
  std::string file;              // kFile only: path (relative paths resolve from the cwd)
  double texel_m = 0.0025;       // size of one texel on the surface, metres
  int size_px = 1024;            // procedural texture side (power of two, 64..4096); repeats
  double mean_dn = 128.0;        // mean brightness, 8-bit digital numbers
  double contrast = 1.0;         // 0 = flat, 1 = nominal
  std::uint32_t seed = 0;        // mixed with the scenario seed
  double checker_m = 0.05;       // kChecker only: square side, metres
};

struct BoxSpec {
  std::string name;
  std::array<double, 3> size_m{0.432, 0.279, 0.109};  // x, y (box frame), height
  std::array<double, 2> center_xy_m{0.0, 0.0};        // centre of the footprint, world
  double base_z_m = 0.0;                              // bottom face height (0 = on the floor)
  double yaw_deg = 0.0;                               // box x axis from world x, CCW
  TextureSpec top;                                    // top face
  TextureSpec side;                                   // the four side faces
};

struct OpeningSpec {
  // Centre along the wall's horizontal axis (from the wall centre) and height above the floor.
  std::array<double, 2> center_m{0.0, 1.0};
  std::array<double, 2> size_m{0.6, 0.6};  // width, height
};

struct WallSpec {
  std::string name;
  // The wall is a vertical rectangle of zero thickness (drawn from both sides). Its horizontal
  // axis is (cos yaw, sin yaw, 0); opening centres are measured along that axis from the wall
  // centre. Its normal is the axis rotated +90 deg about z: (-sin yaw, cos yaw, 0).
  std::array<double, 2> center_xy_m{0.0, 0.0};
  double yaw_deg = 0.0;
  double width_m = 4.0;
  double height_m = 2.5;
  double base_z_m = 0.0;
  TextureSpec texture;
  std::vector<OpeningSpec> openings;  // at most kMaxOpenings, inside the wall, not overlapping
};

enum class MountKind : std::uint8_t { kDown, kForward, kCustom };

struct CameraSpec {
  bool present = true;
  MountKind mount = MountKind::kDown;
  std::array<double, 9> rotation_cb{1, 0, 0, 0, 1, 0, 0, 0, 1};  // kCustom: camera-to-body, row-major
  std::array<double, 3> lever_arm_m{0.0, 0.0, -0.05};            // camera centre in body frame
  int width_px = 640;
  int height_px = 480;
  double fx_px = 667.0;
  double fy_px = 667.0;
  double cx_px = 319.5;
  double cy_px = 239.5;
  double k1 = 0.0;
  double k2 = 0.0;
  double rate_hz = 30.0;
  double exposure_us = 5000.0;   // nominal exposure; image gain scales with exposure / this
  double gain = 1.0;
  double noise_dn = 1.5;         // Gaussian read noise sigma, digital numbers
  double drop_probability = 0.0; // a frame that is never delivered
  struct ExposureChange {
    double t_s = 0.0;
    double exposure_us = 5000.0;
  };
  std::vector<ExposureChange> exposure_changes;  // sorted by t_s
};

// What the flight software believes about its camera, as errors against the true camera of
// [camera] (the one the renderer draws with). All zero (the default): the flight camera table
// carries the true calibration. SIL writes true + error into the flight camera table
// (sil_tables.cpp), so a calibration error reaches the flight and never the simulated image.
struct FlightCameraSpec {
  double fx_error_frac = 0.0;   // flight fx = true fx x (1 + this)
  double fy_error_frac = 0.0;   // flight fy = true fy x (1 + this)
  double cx_error_px = 0.0;     // flight cx = true cx + this
  double cy_error_px = 0.0;     // flight cy = true cy + this
  double k1_error = 0.0;        // flight k1 = true k1 + this
  // Believed mount = R(roll, pitch, yaw; ZYX, body frame) x true camera-to-body rotation.
  std::array<double, 3> mount_error_rpy_deg{0.0, 0.0, 0.0};
  std::array<double, 3> lever_arm_error_m{0.0, 0.0, 0.0};  // flight lever arm = true + this
  bool any() const {
    return fx_error_frac != 0.0 || fy_error_frac != 0.0 || cx_error_px != 0.0 || cy_error_px != 0.0 ||
           k1_error != 0.0 || mount_error_rpy_deg != std::array<double, 3>{0.0, 0.0, 0.0} ||
           lever_arm_error_m != std::array<double, 3>{0.0, 0.0, 0.0};
  }
};

struct VehicleSpec {
  std::array<double, 2> start_xy_m{0.0, 0.0};
  double start_height_m = 0.0;   // height of the feet above the floor at start
  double start_yaw_deg = 0.0;
  bool start_armed = false;
  double mass_kg = 1.2;
  std::array<double, 3> inertia_kgm2{0.0123, 0.0123, 0.0224};
  double arm_length_m = 0.17;
  double gear_half_width_m = 0.075;  // feet at (+-w, +-w) in body x/y
  double gear_height_m = 0.08;       // feet this far below the centre of mass
  double body_radius_m = 0.25;       // collision sphere (rotor tips) for walls and box sides
  double motor_tau_s = 0.03;
  double motor_spindown_tau_s = 0.15;  // after a cut: free-wheeling rotors
  double motor_max_thrust_n = 6.0;
  double yaw_torque_per_thrust_m = 0.016;
  double drag_linear_n_per_mps = 0.15;
  double drag_rot_nm_per_radps = 0.003;
  double max_tilt_deg = 35.0;          // inner loop clamps roll/pitch setpoints
  double att_natural_freq_radps = 18.0;
  double att_damping = 0.8;
  double yaw_natural_freq_radps = 6.0;
};

struct ContactSpec {
  double stiffness_n_per_m = 5000.0;
  double damping_ns_per_m = 60.0;
  double friction = 0.6;
  double wall_stiffness_n_per_m = 2000.0;
  int substeps = 2;  // physics sub-steps per 1 ms step
};

struct PoseSpec {
  double rate_hz = 100.0;
  double latency_ms = 10.0;
  double position_noise_m = 0.0005;
  double attitude_noise_rad = 0.002;
  double dropout_probability = 0.0;
};

struct ImuSpec {
  double rate_hz = 1000.0;
  double accel_noise_mps2 = 0.05;
  double accel_bias_mps2 = 0.05;   // sigma of the per-run constant bias, per axis
  double vibration_mps2 = 0.3;     // amplitude at hover thrust
  bool gyro = true;
  double gyro_noise_radps = 0.003;
};

// Downward range sensor (time-of-flight or lidar altimeter): range along the body's down axis
// to the first surface the beam meets (floor or box), ray-cast against the scene.
struct RangeSpec {
  bool present = true;
  double rate_hz = 50.0;
  double noise_m = 0.005;                // white noise sigma
  double noise_per_m = 0.002;            // extra sigma per metre of range
  double max_range_m = 4.0;              // beyond this: the sample says out of range
  double min_range_m = 0.02;             // closer than this: out of range (the sensor's dead zone)
  double dropout_probability = 0.0;      // a due sample is lost
  std::array<double, 3> offset_b_m{0.0, 0.0, 0.0};  // sensor position in the body frame (FLU)
};

// Barometer: altitude from static pressure, with white noise and a slow random-walk drift.
struct BaroSpec {
  bool present = true;
  double rate_hz = 50.0;
  double noise_m = 0.10;                 // white noise sigma
  double drift_m_per_sqrt_s = 0.005;     // random-walk drift of the altitude reading
  double offset_m = 0.0;                 // reading at the floor at t = 0 (reference error)
  double dropout_probability = 0.0;
};

struct WindSpec {
  std::array<double, 3> mean_mps{0.0, 0.0, 0.0};
  double gust_sigma_mps = 0.0;
  double gust_tau_s = 2.0;
};

enum class MissionKind : std::uint8_t { kLanding, kIngress };

struct MissionSpec {
  MissionKind kind = MissionKind::kLanding;
  std::string target_box;   // landing
  std::string target_wall;  // ingress
  int target_opening = 0;   // ingress: index into the wall's openings
  double takeoff_altitude_m = 1.0;
  std::array<double, 2> search_center_xy_m{0.0, 0.0};
  double search_radius_m = 2.0;
  double search_heading_deg = 0.0;
};

struct SceneSpec {
  TextureSpec floor;
  double floor_half_size_m = 20.0;
  double background_dn = 20.0;
  std::array<double, 3> light_dir{0.3, 0.2, 1.0};
  double ambient = 0.45;
  std::vector<BoxSpec> boxes;
  std::vector<WallSpec> walls;
};

struct Scenario {
  std::string name = "unnamed";
  std::uint64_t seed = 1;
  double duration_s = 120.0;
  VehicleSpec vehicle;
  ContactSpec contact;
  CameraSpec camera;
  FlightCameraSpec flight_camera;  // [flight_camera]: the flight tables' calibration error
  PoseSpec pose;
  ImuSpec imu;
  RangeSpec range;
  BaroSpec baro;
  WindSpec wind;
  SceneSpec scene;
  MissionSpec mission;
  std::vector<FaultSpec> faults;  // [[faults]]: injected on a schedule (empty: none)
};

constexpr std::size_t kMaxBoxes = 8;
constexpr std::size_t kMaxWalls = 8;
constexpr std::size_t kMaxOpenings = 4;

// Result of loading or validating: ok, or the offending key and the rule it broke.
struct ScenarioError {
  bool ok = true;
  std::string key;      // e.g. "scene.boxes[1].size_m"
  std::string message;  // e.g. "must be > 0"
  std::string text() const { return ok ? std::string("ok") : key + ": " + message; }
};

// Parses and validates. Never throws. On error `out` is unspecified.
ScenarioError load_scenario_file(const std::string& path, Scenario& out);
ScenarioError load_scenario_string(const std::string& toml_text, Scenario& out);
// Geometry, ranges, missing texture files, mission target. Call after editing a Scenario in code.
ScenarioError validate_scenario(const Scenario& sc);

// Builders for code that makes scenes (tests, campaign tool).
Scenario default_landing_scenario();   // paper platform (a) on a carpet floor
Scenario default_ingress_scenario();   // 60 x 60 cm opening, room behind
TextureSpec make_texture(TextureKind kind, double texel_m, double mean_dn, std::uint32_t seed);
// Index of the box or wall with that name, -1 if none.
int find_box(const Scenario& sc, const std::string& name);
int find_wall(const Scenario& sc, const std::string& name);

const char* to_string(TextureKind k);
const char* to_string(MountKind k);
const char* to_string(MissionKind k);

}  // namespace sim
