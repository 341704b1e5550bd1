// Flying through a wall opening (ingress): a sweep along the measured wall in front of the
// opening with the standoff and sweep sized to keep it in view, the opening measured from each
// edge's median over the views level with it, the fit check against the vehicle plus margins,
// alignment on the measured wall normal through the opening's centre and the transit along it,
// with a pass gate that waits for a lull in gusts before the wall plane.
#pragma once

#include <cstdint>

#include "autonomy_params.hpp"
#include "estimators.hpp"
#include "mission.hpp"
#include "refinement.hpp"

namespace autonomy {

class IngressMission final : public Mission {
 public:
  explicit IngressMission(MissionCore& core) : Mission(core) {}
  void configure(const IngressConfig& cfg) { cfg_ = cfg; }
  // nullptr if the ingress part is consistent, else why not.
  static const char* invalid(const IngressConfig& c);

  double heading_rad() const override { return cfg_.ingress_yaw_rad; }
  double search_speed_mps() const override { return cfg_.search_speed_mps; }
  bool ramped_legs() const override { return true; }
  void on_takeoff() override {}
  void on_start() override;
  WaypointUse screen(const VisionWaypoint& w, Mode m) override;
  void before_use(Mode) override {}
  void on_used(const VisionWaypoint& w) override;
  void on_detected(const AutonomyInput&) override {}
  std::uint32_t plan_vantage(const AutonomyInput& in) override;
  void on_vision_loss(const AutonomyInput& in) override;
  void fly_leg(const AutonomyInput& in) override;
  void final_estimate(double final_m[3]) const override;
  void begin_approach(const AutonomyInput& in) override;
  void run(const AutonomyInput& in) override;
  // The measured opening size (median of the accepted waypoints' edges).
  double opening_width_m() const override;
  double opening_height_m() const override;

  // The wall's facing yaw (the camera looking along minus its normal): the heading hint plus
  // the median of the views' measured offsets from it; the hint until a view measured the wall.
  double wall_yaw_rad() const;
  std::uint32_t wall_normal_views() const { return wall_yaw_off_.n(); }
  // The yaw the pass line is flown along, fixed when the approach begins.
  double pass_yaw_rad() const { return pass_yaw_rad_; }
  // Sized views left out of the opening's size and centre because they were not level with it.
  std::uint32_t off_level_views() const { return off_level_views_; }
  // A view is level with the opening when the camera's height at its exposure is within
  // kLevelFrac of the opening's half height (that view's) from the opening's centre.
  bool level_view(const VisionWaypoint& w) const;

  const ScalarMean& width() const { return width_; }
  const ScalarMean& height() const { return height_; }
  // Pass gate: times the vehicle backed off from the wall after committing.
  std::uint32_t pass_backoffs() const { return pass_backoffs_; }
  bool pass_committed() const { return pass_committed_; }

 private:
  // A view's measured wall facing yaw minus the heading hint (rad, wrapped); false when the
  // view has no normal, the wall is not near vertical, or it faces more than kMaxWallYawOffRad
  // away from the hint (not the wall the hint faces).
  bool wall_yaw_offset(const VisionWaypoint& w, double& off_rad) const;
  // The waypoint lies ahead of the newest vehicle position along the heading, no farther than
  // ingress_max_range_m (a wall seen through the opening is farther).
  bool in_range(const VisionWaypoint& w) const;
  // Height of the next vantage point (mean_z_m: the statistics' mean).
  double vantage_z_m(double mean_z_m) const;
  // Standoff and largest sweep offset that keep the measured opening in view.
  double sweep_cap_m();
  void run_align(const AutonomyInput& in);
  void run_transit(const AutonomyInput& in);
  // Transit: whether the carrot may advance this tick (commit, back-off, lull).
  bool pass_gate(const AutonomyInput& in, double along_m, double cross_m, double vert_m);
  double pass_margin_m(bool vertical) const;  // measured per-side margin (fit size - vehicle) / 2
  // The vehicle's radius as the pass sees it (the larger half-size) and the carrot's
  // along-line position of the hold point: the sphere's front pass_hold_m before the wall plane.
  double vehicle_radius_m() const;
  double pass_hold_s_m() const { return standoff_m_ - vehicle_radius_m() - cfg_.pass_hold_m; }

  // A vision loss backs off this far from the wall: an opening larger than first measured (a
  // partial box at detection) may not fit the view at the standoff.
  static constexpr double kVisionLossBackoffM = 0.4;
  // A leg whose travel along the camera's axis exceeds this times its travel across it gives
  // vision no reference frame (vision's ingress.max_axial_baseline_ratio).
  static constexpr double kBlindLegAxialRatio = 0.5;
  // The opening fills at most this fraction of the view's height: a large opening in a
  // sparsely textured wall otherwise out-features the wall (the room behind it becomes the
  // dominant plane) and is not found.
  static constexpr double kMaxViewFill = 0.55;
  // Horizon of the pass gate's lull prediction (position + velocity).
  static constexpr double kPassPredictS = 0.3;
  // Once committed, a back-off is still possible while the sphere's front is more than this
  // short of the wall plane: from the hold point the vehicle is slow there (< 0.3 m/s) and the
  // retreating carrot stops it a few centimetres on.
  static constexpr double kPassStopM = 0.07;
  // The commit is judged with the vehicle at the hold point (along-track), not on its way.
  static constexpr double kPassAtHoldM = 0.10;
  // The hold point past the wall leaves the body at least this clear of the wall plane.
  static constexpr double kMinClearPastWallM = 0.05;
  // A wall normal more than this from horizontal is not a wall (sin of 20 deg).
  static constexpr double kMaxWallNormalZ = 0.34;
  // The measured wall may face this far from the heading hint (60 deg); beyond it the plane is
  // another surface.
  static constexpr double kMaxWallYawOffRad = 1.047;
  // Each refinement leg turns the camera at most this far toward the measured wall (10 deg),
  // so that consecutive frames keep most features in view for vision's pairs.
  static constexpr double kMaxLegYawStepRad = 0.1745;
  // Level view: the camera within the middle half of the opening's height. From farther above
  // or below, the room seen past the sill or lintel reads the height low.
  static constexpr double kLevelFrac = 0.5;

  IngressConfig cfg_;
  ScalarMean width_, height_;
  // Opening width / height medians: a few frames with an edge on the room behind the opening
  // must not move the size the fit check uses.
  ScalarMedian width_med_, height_med_;
  // Every sized view's width / height, level or not: the standoff before a level view is in.
  ScalarMedian seen_width_med_, seen_height_med_;
  OpeningEdges edges_;
  ScalarMedian wall_yaw_off_;       // views' wall facing yaw - heading hint, rad
  double leg_yaw_rad_ = 0;          // camera yaw of the refinement leg being flown
  double pass_yaw_rad_ = 0;         // the pass line's yaw (the measured wall's, at the approach)
  std::uint32_t off_level_views_ = 0;
  bool newest_off_level_ = false;   // the newest sized view was not level: off_level_z_m_ is its centre
  double off_level_z_m_ = 0;
  double sweep_side_ = 1.0;   // side of the mean the next vantage point is on
  double standoff_m_ = 1.5;   // distance from the wall for this opening's size
  double backoff_m_ = 0;      // added to the standoff after a vision loss
  double transit_s_m_ = 0;    // progress along the ingress line
  bool pass_committed_ = false;
  std::uint32_t pass_backoffs_ = 0;
};

}  // namespace autonomy
