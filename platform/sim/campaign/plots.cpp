#include "plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace campaign {

namespace {
struct Frame {
  double x0, x1, y0, y1;
  int l = 80, r = 20, t = 40, b = 60, w, h;
  cv::Point map(double x, double y) const {
    const double u = l + (x - x0) / (x1 - x0) * (w - l - r);
    const double v = (h - b) - (y - y0) / (y1 - y0) * (h - t - b);
    return cv::Point(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
  }
};

double nice_step(double span) {
  const double raw = span / 6.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

void draw_axes(cv::Mat& img, const Frame& f, const PlotSpec& s) {
  const cv::Scalar black(0, 0, 0), grid(225, 225, 225);
  const double sx = nice_step(f.x1 - f.x0), sy = nice_step(f.y1 - f.y0);
  char buf[32];
  for (double x = std::ceil(f.x0 / sx) * sx; x <= f.x1 + 1e-12; x += sx) {
    cv::line(img, f.map(x, f.y0), f.map(x, f.y1), grid, 1);
    std::snprintf(buf, sizeof buf, "%g", std::fabs(x) < 1e-12 ? 0.0 : x);
    cv::putText(img, buf, f.map(x, f.y0) + cv::Point(-12, 18), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
  }
  for (double y = std::ceil(f.y0 / sy) * sy; y <= f.y1 + 1e-12; y += sy) {
    cv::line(img, f.map(f.x0, y), f.map(f.x1, y), grid, 1);
    std::snprintf(buf, sizeof buf, "%g", std::fabs(y) < 1e-12 ? 0.0 : y);
    cv::putText(img, buf, f.map(f.x0, y) + cv::Point(-60, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
  }
  cv::rectangle(img, f.map(f.x0, f.y1), f.map(f.x1, f.y0), black, 1);
  cv::putText(img, s.title, cv::Point(f.l, 25), cv::FONT_HERSHEY_SIMPLEX, 0.6, black, 1, cv::LINE_AA);
  cv::putText(img, s.xlabel, cv::Point(f.w / 2 - 40, f.h - 15), cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  cv::putText(img, s.ylabel, cv::Point(5, f.t - 8), cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
}
}  // namespace

bool plot(const PlotSpec& spec, const std::vector<Series>& series, const std::string& path) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Series& s : series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (x0 > x1) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
  const double mx = std::max((x1 - x0) * 0.08, 1e-3), my = std::max((y1 - y0) * 0.08, 1e-3);
  x0 -= mx; x1 += mx; y0 -= my; y1 += my;
  Frame f{x0, x1, y0, y1, 80, 20, 40, 60, 0, 0};
  f.w = spec.width_px;
  f.h = spec.height_px;
  if (spec.equal_aspect) {
    // Same metres per pixel on both axes: grow the tighter axis.
    const double px_w = f.w - f.l - f.r, px_h = f.h - f.t - f.b;
    const double sx = (f.x1 - f.x0) / px_w, sy = (f.y1 - f.y0) / px_h;
    if (sx > sy) {
      const double c = 0.5 * (f.y0 + f.y1), half = 0.5 * sx * px_h;
      f.y0 = c - half; f.y1 = c + half;
    } else {
      const double c = 0.5 * (f.x0 + f.x1), half = 0.5 * sy * px_w;
      f.x0 = c - half; f.x1 = c + half;
    }
  }
  try {
    cv::Mat img(f.h, f.w, CV_8UC3, cv::Scalar(255, 255, 255));
    draw_axes(img, f, spec);
    int legend_y = f.t + 15;
    for (const Series& s : series) {
      const cv::Scalar c(s.b, s.g, s.r);
      const std::size_t n = std::min(s.x.size(), s.y.size());
      for (std::size_t i = 0; i < n; ++i) {
        const cv::Point p = f.map(s.x[i], s.y[i]);
        if (s.markers) {
          cv::drawMarker(img, p, c, cv::MARKER_CROSS, 8, 1, cv::LINE_AA);
        } else if (s.circles) {
          cv::circle(img, p, 4, c, 1, cv::LINE_AA);
        } else if (i > 0) {
          cv::line(img, f.map(s.x[i - 1], s.y[i - 1]), p, c, 2, cv::LINE_AA);
        }
      }
      if (!s.label.empty()) {
        cv::putText(img, s.label, cv::Point(f.w - f.r - 230, legend_y), cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1,
                    cv::LINE_AA);
        legend_y += 18;
      }
    }
    return cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "campaign: plot %s failed: %s\n", path.c_str(), e.what());
    return false;
  }
}

bool plot_fig10(const sil::SilReport& r, const std::string& path) {
  Series raw{{}, {}, 60, 60, 200, true, false, "raw waypoints"};
  Series est{{}, {}, 200, 80, 0, false, true, "refined estimate"};
  Series truth{{}, {}, 0, 160, 0, false, true, "true platform centre"};
  for (const auto& w : r.raw_waypoints) { raw.x.push_back(w.p_m[0]); raw.y.push_back(w.p_m[1]); }
  for (const auto& e : r.estimates) { est.x.push_back(e.mean_m[0]); est.y.push_back(e.mean_m[1]); }
  truth.x.push_back(r.target_center_m[0]);
  truth.y.push_back(r.target_center_m[1]);
  PlotSpec s{"Landing point estimate refinement: " + r.scenario, "x [m]", "y [m]", true};
  return plot(s, {raw, est, truth}, path);
}

bool plot_fig11(const sil::SilReport& r, const std::string& path) {
  Series raw{{}, {}, 60, 60, 200, true, false, "raw waypoint height"};
  Series est{{}, {}, 200, 80, 0, false, false, "estimated height"};
  Series truth{{}, {}, 0, 160, 0, false, false, "true height"};
  for (const auto& w : r.raw_waypoints) { raw.x.push_back(w.t_s); raw.y.push_back(w.p_m[2]); }
  for (const auto& e : r.estimates) { est.x.push_back(e.t_s); est.y.push_back(e.mean_m[2]); }
  if (!r.estimates.empty() && r.platform_height_true_m.ok()) {
    truth.x = {r.estimates.front().t_s, r.estimates.back().t_s};
    truth.y = {r.platform_height_true_m.value, r.platform_height_true_m.value};
  }
  PlotSpec s{"Landing spot height estimation: " + r.scenario, "t [s]", "height [m]"};
  return plot(s, {raw, est, truth}, path);
}

bool plot_trajectory_top(const sil::SilReport& r, const std::string& path) {
  Series tr{{}, {}, 90, 90, 90, false, false, "trajectory (truth)"};
  Series tgt{{}, {}, 0, 160, 0, false, true, "target"};
  for (const auto& p : r.trajectory) { tr.x.push_back(p.truth_m[0]); tr.y.push_back(p.truth_m[1]); }
  tgt.x.push_back(r.target_center_m[0]);
  tgt.y.push_back(r.target_center_m[1]);
  PlotSpec s{"Trajectory from above: " + r.scenario, "x [m]", "y [m]", true};
  return plot(s, {tr, tgt}, path);
}

bool plot_trajectory_side(const sil::SilReport& r, const std::string& path) {
  Series tr{{}, {}, 90, 90, 90, false, false, "trajectory (truth)"};
  Series tgt{{}, {}, 0, 160, 0, false, true, "target"};
  for (const auto& p : r.trajectory) { tr.x.push_back(p.truth_m[0]); tr.y.push_back(p.truth_m[2]); }
  tgt.x.push_back(r.target_center_m[0]);
  tgt.y.push_back(r.target_center_m[2]);
  PlotSpec s{"Trajectory from the side: " + r.scenario, "x [m]", "z [m]", true};
  return plot(s, {tr, tgt}, path);
}

bool plot_fig12(const sil::SilReport& r, const std::string& path) {
  Series raw{{}, {}, 60, 60, 200, true, false, "raw width"};
  Series est{{}, {}, 200, 80, 0, false, false, "median width (fit check)"};
  Series truth{{}, {}, 0, 160, 0, false, false, "true width"};
  for (const auto& w : r.raw_waypoints) {
    if (!(w.width_m > 0)) continue;  // no size measured (an edge not found): not a width of 0
    raw.x.push_back(w.t_s);
    raw.y.push_back(w.width_m);
  }
  for (const auto& e : r.estimates) { est.x.push_back(e.t_s); est.y.push_back(e.width_m); }
  if (!r.estimates.empty() && r.opening_width_true_m.ok()) {
    truth.x = {r.estimates.front().t_s, r.estimates.back().t_s};
    truth.y = {r.opening_width_true_m.value, r.opening_width_true_m.value};
  }
  PlotSpec s{"Opening width estimation: " + r.scenario, "t [s]", "width [m]"};
  return plot(s, {raw, est, truth}, path);
}

}  // namespace campaign
