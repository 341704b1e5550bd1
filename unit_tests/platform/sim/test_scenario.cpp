// Scenario loading and rejection: every shipped file loads; bad input names the key.
#include <cmath>
#include <string>

#include <CppUTest/TestHarness.h>

#include "scenario.hpp"

namespace {

std::string base_toml() {
  return R"(
[scenario]
name = "t"
seed = 3
[scene]
floor = { kind = "carpet", texel_m = 0.003, size_px = 256 }
[[scene.boxes]]
name = "platform"
size_m = [0.432, 0.279, 0.109]
center_xy_m = [1.5, 0.5]
top = { kind = "paper", size_px = 256 }
side = { kind = "paper", size_px = 256 }
[mission]
kind = "landing"
target_box = "platform"
)";
}

sim::ScenarioError load(const std::string& text) {
  sim::Scenario sc;
  return sim::load_scenario_string(text, sc);
}

void check_rejected(const std::string& text, const char* key_part) {
  const sim::ScenarioError e = load(text);
  CHECK_FALSE_TEXT(e.ok, "scenario should have been rejected");
  CHECK_TEXT(e.key.find(key_part) != std::string::npos, (std::string("error names the wrong key: ") + e.text()).c_str());
  CHECK(!e.message.empty());
}

}  // namespace

TEST_GROUP(SimScenario){};

TEST(SimScenario, BaseLoads) {
  sim::Scenario sc;
  const sim::ScenarioError e = sim::load_scenario_string(base_toml(), sc);
  CHECK_TEXT(e.ok, e.text().c_str());
  STRCMP_EQUAL("t", sc.name.c_str());
  CHECK_EQUAL(3u, sc.seed);
  CHECK_EQUAL(1u, sc.scene.boxes.size());
  DOUBLES_EQUAL(0.109, sc.scene.boxes[0].size_m[2], 1e-12);
  CHECK(sc.scene.boxes[0].top.kind == sim::TextureKind::kPaper);
}

TEST(SimScenario, ShippedScenariosLoad) {
  const char* files[] = {"tables/scenarios/landing_a.toml", "tables/scenarios/landing_b.toml",
                         "tables/scenarios/landing_c.toml", "tables/scenarios/ingress_60cm.toml",
                         "tables/scenarios/ingress_no_opening.toml"};
  for (const char* f : files) {
    sim::Scenario sc;
    const sim::ScenarioError e = sim::load_scenario_file(f, sc);
    CHECK_TEXT(e.ok, (std::string(f) + ": " + e.text()).c_str());
  }
}

TEST(SimScenario, PaperPlatformSizes) {
  const struct {
    const char* file;
    double x, y, z;
  } want[] = {{"tables/scenarios/landing_a.toml", 0.432, 0.279, 0.109},
              {"tables/scenarios/landing_b.toml", 0.432, 0.279, 0.219},
              {"tables/scenarios/landing_c.toml", 0.216, 0.279, 0.219}};
  for (const auto& w : want) {
    sim::Scenario sc;
    CHECK(sim::load_scenario_file(w.file, sc).ok);
    const int b = sim::find_box(sc, sc.mission.target_box);
    CHECK(b >= 0);
    const sim::BoxSpec& box = sc.scene.boxes[static_cast<std::size_t>(b)];
    DOUBLES_EQUAL(w.x, box.size_m[0], 1e-9);
    DOUBLES_EQUAL(w.y, box.size_m[1], 1e-9);
    DOUBLES_EQUAL(w.z, box.size_m[2], 1e-9);
    // Away from the start point (the brief: 1.5 to 2.5 m).
    const double d = std::hypot(box.center_xy_m[0] - sc.vehicle.start_xy_m[0], box.center_xy_m[1] - sc.vehicle.start_xy_m[1]);
    CHECK(d >= 1.5 && d <= 2.5);
  }
}

TEST(SimScenario, RejectsMissingFile) {
  sim::Scenario sc;
  const sim::ScenarioError e = sim::load_scenario_file("tables/scenarios/does_not_exist.toml", sc);
  CHECK_FALSE(e.ok);
  CHECK(e.message.find("does_not_exist") != std::string::npos);
}

TEST(SimScenario, RejectsSyntaxError) {
  check_rejected("[scenario\nname = 1", "(file)");
}

TEST(SimScenario, RejectsUnknownKey) {
  std::string t = base_toml();
  t.replace(t.find("seed = 3"), 8, "seed = 3\nsed = 4");
  check_rejected(t, "scenario.sed");
}

TEST(SimScenario, RejectsUnknownKeyInBox) {
  std::string t = base_toml();
  t.replace(t.find("center_xy_m = [1.5, 0.5]"), 24, "center_xy_m = [1.5, 0.5]\ncolour = 3");
  check_rejected(t, "scene.boxes[0].colour");
}

TEST(SimScenario, RejectsNegativeSize) {
  std::string t = base_toml();
  t.replace(t.find("[0.432, 0.279, 0.109]"), 21, "[0.432, -0.279, 0.109]");
  check_rejected(t, "scene.boxes[0].size_m");
}

TEST(SimScenario, RejectsBoxUnderFloor) {
  std::string t = base_toml();
  t.replace(t.find("center_xy_m = [1.5, 0.5]"), 24, "center_xy_m = [1.5, 0.5]\nbase_z_m = -0.2");
  check_rejected(t, "scene.boxes[0].base_z_m");
}

TEST(SimScenario, RejectsOverlappingBoxes) {
  std::string t = base_toml();
  t += R"(
[[scene.boxes]]
name = "second"
size_m = [0.3, 0.3, 0.1]
center_xy_m = [1.6, 0.55]
)";
  // The [[scene.boxes]] after [mission] still belongs to scene (TOML array-of-tables path).
  check_rejected(t, "scene.boxes[1]");
}

TEST(SimScenario, RejectsMissingTextureFile) {
  std::string t = base_toml();
  const std::string old_floor = R"(floor = { kind = "carpet", texel_m = 0.003, size_px = 256 })";
  t.replace(t.find(old_floor), old_floor.size(), R"(floor = { kind = "file", file = "/nonexistent/floor.jpg" })");
  check_rejected(t, "scene.floor.file");
}

TEST(SimScenario, RejectsOutOfRangeValue) {
  std::string t = base_toml();
  t += "\n[camera]\nfx_px = -5.0\n";
  check_rejected(t, "camera.fx_px");
}

TEST(SimScenario, RejectsWrongType) {
  std::string t = base_toml();
  t += "\n[pose]\nrate_hz = \"fast\"\n";
  check_rejected(t, "pose.rate_hz");
}

TEST(SimScenario, RejectsOpeningLargerThanWall) {
  std::string t = base_toml();
  t += R"(
[[scene.walls]]
name = "w"
center_xy_m = [4.0, 0.0]
width_m = 1.0
height_m = 2.0
[[scene.walls.openings]]
center_m = [0.0, 1.0]
size_m = [1.5, 0.6]
)";
  check_rejected(t, "scene.walls[0].openings[0].size_m");
}

TEST(SimScenario, RejectsUnknownMissionTarget) {
  std::string t = base_toml();
  t.replace(t.find(R"(target_box = "platform")"), 23, R"(target_box = "nowhere")");
  check_rejected(t, "mission.target_box");
}

TEST(SimScenario, ProgrammaticBuildAndPerturb) {
  sim::Scenario sc = sim::default_landing_scenario();
  CHECK_TEXT(sim::validate_scenario(sc).ok, sim::validate_scenario(sc).text().c_str());
  sc.scene.boxes[0].center_xy_m = {-1.2, 1.7};
  sc.scene.floor.kind = sim::TextureKind::kGravel;
  sc.pose.position_noise_m = 0.002;
  sc.wind.gust_sigma_mps = 0.5;
  CHECK(sim::validate_scenario(sc).ok);
  sc.scene.boxes[0].size_m[0] = 0.0;
  const sim::ScenarioError e = sim::validate_scenario(sc);
  CHECK_FALSE(e.ok);
  STRCMP_EQUAL("scene.boxes[0].size_m", e.key.c_str());
}

// Every section is checked by the same schema machinery as the flight tables (fsw::Table):
// choices, unknown keys inside inline tables and arrays of tables, element counts.
TEST(SimScenario, RejectsAChoiceNotInItsList) {
  std::string t = base_toml();
  t.replace(t.find(R"(kind = "landing")"), 16, R"(kind = "lnding")");
  sim::Scenario sc;
  const sim::ScenarioError e = sim::load_scenario_string(t, sc);
  CHECK_FALSE(e.ok);
  STRCMP_EQUAL("mission.kind", e.key.c_str());
  CHECK_TEXT(e.message.find("landing, ingress") != std::string::npos, e.message.c_str());
}

TEST(SimScenario, RejectsUnknownKeyInAnInlineTexture) {
  std::string t = base_toml();
  const std::string old_floor = R"(floor = { kind = "carpet", texel_m = 0.003, size_px = 256 })";
  t.replace(t.find(old_floor), old_floor.size(), R"(floor = { kind = "carpet", colour = 3 })");
  check_rejected(t, "scene.floor.colour");
}

TEST(SimScenario, RejectsAnArrayOfTheWrongLength) {
  std::string t = base_toml();
  t.replace(t.find("center_xy_m = [1.5, 0.5]"), 24, "center_xy_m = [1.5, 0.5, 0.0]");
  check_rejected(t, "scene.boxes[0].center_xy_m");
}

TEST(SimScenario, RejectsAnExposureStepOutOfRange) {
  std::string t = base_toml();
  t += "\n[[camera.exposure_change]]\nt_s = 1.0\nexposure_us = 5.0\n";
  check_rejected(t, "camera.exposure_change[0].exposure_us");
}
