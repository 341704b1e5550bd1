// Campaign plots drawn with OpenCV into PNG files (no plotting library on the target).
#pragma once

#include <string>
#include <vector>

#include "sil_report.hpp"

namespace campaign {

struct Series {
  std::vector<double> x, y;
  int b = 0, g = 0, r = 0;  // colour
  bool markers = false;     // crosses instead of a line
  bool circles = false;
  std::string label;
};

struct PlotSpec {
  std::string title, xlabel, ylabel;
  bool equal_aspect = false;
  int width_px = 800, height_px = 600;
};

// Returns false if the image could not be written (OpenCV errors are caught).
bool plot(const PlotSpec& spec, const std::vector<Series>& series, const std::string& path);

// Paper figure 10: raw lateral waypoints (crosses) and the refined estimate as each
// measurement comes in (circles), with the true platform centre.
bool plot_fig10(const sil::SilReport& r, const std::string& path);
// Paper figure 11: estimated platform height over time vs the true height.
bool plot_fig11(const sil::SilReport& r, const std::string& path);
// Trajectory from above (x-y) and from the side (horizontal distance - z).
bool plot_trajectory_top(const sil::SilReport& r, const std::string& path);
bool plot_trajectory_side(const sil::SilReport& r, const std::string& path);
// Paper figure 12: opening width estimate during refinement.
bool plot_fig12(const sil::SilReport& r, const std::string& path);

}  // namespace campaign
