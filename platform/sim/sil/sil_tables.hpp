// A scenario's settings applied to a copy of the flight tables, shared by the SIL runner
// (sil_runner.cpp: per-run temp copy) and the HIL bench (bench_sim --prepare-tables), so a
// bench run flies exactly the configuration make sim flies. Text edits of single keys
// (lib/table_text); not on the scheduled path (start-up tooling only).
#pragma once

#include <string>

#include "scenario.hpp"
#include "table_text.hpp"

namespace sil {

bool read_file(const std::string& path, std::string& out);
bool write_file(const std::string& path, const std::string& text);

// One key set as text, section-aware ("landing.refine_height_m" goes into [landing]).
using table_text::set_key;

std::string fmt(double v);                              // "%.6f", the text both runners write
std::string array_of(const double* v, std::size_t n);   // "[a, b, c]"

// The scenario defines the camera: intrinsics, size, mount and lever arm (camera.toml).
void camera_overrides(std::string& cam, const sim::Scenario& sc);
// Ingress: the search runs along the wall through the scenario's search centre (autonomy.toml).
void ingress_overrides(std::string& aut, const sim::Scenario& sc);
// Landing: a lawnmower over the scenario's search square, lanes 1 m apart (autonomy.toml).
void landing_overrides(std::string& aut, const sim::Scenario& sc);

// Applies the scenario's overrides for the table file called name (camera.toml,
// autonomy.toml, vision.toml); other tables are left as they are. True if it edited text.
bool apply_scenario_overrides(const std::string& name, std::string& text, const sim::Scenario& sc);

}  // namespace sil
