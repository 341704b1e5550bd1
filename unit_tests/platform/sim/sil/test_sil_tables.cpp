// The flight camera table SIL writes from a scenario: [camera] is the true camera the renderer
// draws with; [flight_camera] is the calibration error the flight believes on top of it. The
// written table is read back through the flight's own calibration reader (lib/camera_model).
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <string>

#include "camera_calibration.hpp"
#include "camera_model.hpp"
#include "fsw/table.hpp"
#include "scenario.hpp"
#include "sil_tables.hpp"

namespace {

const char* const kTableHead = "source = \"sim\"\nwidth = 640\nheight = 480\nfx = 420.0\nfy = 420.0\n"
                               "cx = 319.5\ncy = 239.5\nk1 = 0.0\nk2 = 0.0\nmount = \"down\"\n"
                               "lever_arm_m = [0.0, 0.0, -0.05]\n";

// The flight's view of the camera table SIL writes for sc.
bool flight_calibration(const sim::Scenario& sc, camera::Params& out) {
  std::string text = kTableHead;
  sil::camera_overrides(text, sc);
  fsw::Table t(camera::kTableSchema);
  if (t.load_string(text.c_str(), "camera.toml") != fsw::TableStatus::kOk || !t.activate()) return false;
  return camera::read_params(t.active(), out);
}

sim::Scenario load(const std::string& extra) {
  const std::string text =
      "[scenario]\nname = \"cal\"\n[camera]\nfx_px = 667.0\nfy_px = 667.0\n"
      "[scene]\n[[scene.boxes]]\nname = \"p\"\nsize_m = [0.4, 0.3, 0.1]\ncenter_xy_m = [2.0, 0.0]\n"
      "[mission]\nkind = \"landing\"\ntarget_box = \"p\"\n" +
      extra;
  sim::Scenario sc;
  const sim::ScenarioError e = sim::load_scenario_string(text, sc);
  CHECK_TEXT(e.ok, e.text().c_str());
  return sc;
}

double max_abs_diff(const double* a, const Eigen::Matrix3d& b) {
  double worst = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) worst = std::fmax(worst, std::fabs(a[3 * i + j] - b(i, j)));
  return worst;
}

}  // namespace

TEST_GROUP(FlightCamera) {};

TEST(FlightCamera, WithoutTheSectionTheFlightCarriesTheTrueCalibration) {
  const sim::Scenario sc = load("");
  camera::Params p;
  CHECK(flight_calibration(sc, p));
  DOUBLES_EQUAL(667.0, p.fx, 1e-6);
  DOUBLES_EQUAL(667.0, p.fy, 1e-6);
  DOUBLES_EQUAL(319.5, p.cx, 1e-6);
  DOUBLES_EQUAL(239.5, p.cy, 1e-6);
  STRCMP_EQUAL("down", p.mount);
  DOUBLES_EQUAL(-0.05, p.lever_arm_m[2], 1e-9);
}

TEST(FlightCamera, OnePercentFxErrorReachesTheFlightTableAndNotTheSimulatedCamera) {
  const sim::Scenario sc = load("[flight_camera]\nfx_error_frac = 0.01\n");
  camera::Params p;
  CHECK(flight_calibration(sc, p));
  DOUBLES_EQUAL(673.67, p.fx, 1e-6);  // the flight believes 1 % more
  DOUBLES_EQUAL(667.0, p.fy, 1e-6);   // the other terms stay true
  const sim::CameraModel truth = sim::CameraModel::from_spec(sc.camera);
  DOUBLES_EQUAL(667.0, truth.fx(), 1e-9);  // the renderer still draws with the true focal length
}

TEST(FlightCamera, EveryTermOfTheErrorLandsOnItsTableKey) {
  const sim::Scenario sc = load(
      "[flight_camera]\nfy_error_frac = -0.01\ncx_error_px = 4.0\ncy_error_px = -3.0\nk1_error = 0.02\n"
      "lever_arm_error_m = [0.01, -0.01, 0.005]\n");
  camera::Params p;
  CHECK(flight_calibration(sc, p));
  DOUBLES_EQUAL(660.33, p.fy, 1e-6);
  DOUBLES_EQUAL(323.5, p.cx, 1e-6);
  DOUBLES_EQUAL(236.5, p.cy, 1e-6);
  DOUBLES_EQUAL(0.02, p.k1, 1e-9);
  DOUBLES_EQUAL(0.01, p.lever_arm_m[0], 1e-9);
  DOUBLES_EQUAL(-0.01, p.lever_arm_m[1], 1e-9);
  DOUBLES_EQUAL(-0.045, p.lever_arm_m[2], 1e-9);
  const sim::CameraModel truth = sim::CameraModel::from_spec(sc.camera);
  DOUBLES_EQUAL(319.5, truth.cx(), 1e-9);
  DOUBLES_EQUAL(-0.05, truth.t_cb().z(), 1e-9);
}

TEST(FlightCamera, AMountErrorRotatesTheBelievedMountInTheBodyFrame) {
  const sim::Scenario sc = load("[flight_camera]\nmount_error_rpy_deg = [1.0, -0.5, 0.25]\n");
  camera::Params p;
  CHECK(flight_calibration(sc, p));
  const double d2r = M_PI / 180.0;
  const Eigen::Matrix3d err = (Eigen::AngleAxisd(0.25 * d2r, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-0.5 * d2r, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(1.0 * d2r, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
  CHECK(max_abs_diff(p.r_cb, err * sim::CameraModel::down_mount()) < 1e-5);  // table keeps 6 decimals
  CHECK(max_abs_diff(p.r_cb, sim::CameraModel::down_mount()) > 0.01);       // and it is not the true one
}

TEST(FlightCamera, AForwardCameraWithAMountErrorStaysTheForwardCamera) {
  // The camera app picks the forward device by the mount's name: a misaligned forward camera
  // must still be "forward", with the error as the misalignment after the mount.
  sim::Scenario sc = load("[flight_camera]\nmount_error_rpy_deg = [0.0, 1.0, 0.0]\n");
  sc.camera.mount = sim::MountKind::kForward;
  camera::Params p;
  CHECK(flight_calibration(sc, p));
  STRCMP_EQUAL("forward", p.mount);
  CHECK(p.forward);
  const Eigen::Matrix3d err = Eigen::AngleAxisd(M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  CHECK(max_abs_diff(p.r_cb, err * sim::CameraModel::forward_mount()) < 1e-9);
}

TEST(FlightCamera, ACustomTrueMountReachesTheFlightUnchanged) {
  // A forward camera tilted 20 degrees down, given as a custom rotation.
  const double t = 20.0 * M_PI / 180.0;
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d r = tilt * sim::CameraModel::forward_mount();
  char m[512];
  std::snprintf(m, sizeof m, "[camera]\nmount = \"custom\"\nrotation_cb = [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g]\n",
                r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  std::string text = std::string("[scenario]\nname = \"c\"\n") + m +
                     "[scene]\n[[scene.boxes]]\nname = \"p\"\ncenter_xy_m = [2.0, 0.0]\n[mission]\nkind = \"landing\"\ntarget_box = \"p\"\n";
  sim::Scenario sc;
  const sim::ScenarioError e = sim::load_scenario_string(text, sc);
  CHECK_TEXT(e.ok, e.text().c_str());
  camera::Params p;
  CHECK(flight_calibration(sc, p));
  CHECK(max_abs_diff(p.r_cb, r) < 1e-5);
}

TEST(FlightCamera, AnErrorThatPutsThePrincipalPointOutsideTheImageIsRefusedByName) {
  sim::Scenario sc = load("");
  sc.flight_camera.cx_error_px = -330.0;  // outside the section's range
  sim::ScenarioError e = sim::validate_scenario(sc);
  CHECK_FALSE(e.ok);
  STRCMP_EQUAL("flight_camera.cx_error_px", e.key.c_str());
  sc.flight_camera.cx_error_px = 0.0;
  sc.camera.cx_px = 630.0;
  sc.flight_camera.cx_error_px = 20.0;  // in range, but 650 px is past the 640 px image
  e = sim::validate_scenario(sc);
  CHECK_FALSE(e.ok);
  STRCMP_EQUAL("flight_camera.cx_error_px", e.key.c_str());
}

TEST(FlightCamera, AnUnknownKeyInTheSectionIsRefused) {
  sim::Scenario sc;
  const sim::ScenarioError e = sim::load_scenario_string(
      "[scenario]\nname = \"c\"\n[flight_camera]\nfx = 600.0\n[scene]\n[[scene.boxes]]\nname = \"p\"\ncenter_xy_m = [2.0, 0.0]\n"
      "[mission]\nkind = \"landing\"\ntarget_box = \"p\"\n",
      sc);
  CHECK_FALSE(e.ok);
  CHECK(e.key.find("flight_camera") != std::string::npos);
}
