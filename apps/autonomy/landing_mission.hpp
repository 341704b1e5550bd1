// Landing on the elevated platform (paper section 3.4): vantage points drawn around the
// running mean (or a ring round the detection seed after a vision loss), waypoint gates for
// views that bias the aim point, the final estimate from medians, then the approach inside
// the radial tolerance and the fast final drop from a settled hover with the gear squared to
// the platform.
#pragma once

#include <cstdint>

#include "autonomy_params.hpp"
#include "candidates.hpp"
#include "estimators.hpp"
#include "mission.hpp"

namespace autonomy {

class LandingMission final : public Mission {
 public:
  explicit LandingMission(MissionCore& core) : Mission(core) {}
  void configure(const LandingConfig& cfg) { cfg_ = cfg; }
  // nullptr if the landing part is consistent (with the common part), else why not.
  static const char* invalid(const LandingConfig& c, const CommonConfig& common);
  // The two rules the table schema also states (autonomy_table.cpp calls these): the fast
  // drop starts below the vantage height, and drops at least as fast as the approach descends.
  static bool threshold_below_refine(const LandingConfig& c) { return c.threshold_height_m < c.refine_height_m; }
  static bool drop_faster_than_descent(const LandingConfig& c, const CommonConfig& common) {
    return c.drop_speed_mps >= common.v_des_mps;
  }

  double heading_rad() const override { return cfg_.search_yaw_rad; }
  double search_speed_mps() const override { return cfg_.landing_search_speed_mps; }
  bool ramped_legs() const override { return cfg_.refine_speed_mps > 0; }
  void on_takeoff() override;
  void on_start() override;
  WaypointUse screen(const VisionWaypoint& w, Mode m) override;
  void before_use(Mode m) override;
  void on_used(const VisionWaypoint& w) override;
  void on_detected(const AutonomyInput& in) override;
  std::uint32_t plan_vantage(const AutonomyInput& in) override;
  void on_vision_loss(const AutonomyInput& in) override;
  void fly_leg(const AutonomyInput& in) override;
  void final_estimate(double final_m[3]) const override;
  void begin_approach(const AutonomyInput& in) override;
  void run(const AutonomyInput& in) override;
  bool choose_target(const AutonomyInput& in, bool lap_complete, double seed_m[3]) override;
  bool on_cut_view(const VisionWaypoint& w) override;
  bool choosing() const { return cfg_.choose_target; }
  // The operator's target (AUTONOMY.SELECT_TARGET): the candidate nearest the point within its
  // half side is taken as soon as detection sees it; clear hands the choice back to the rule.
  void name_target(const double xy_m[2], bool clear);
  bool target_named() const { return named_; }
  // Vantage height above the estimate (refine_view_fill): from the top's measured size and the
  // camera's field of view, raised by the climbs on cut views, within
  // [refine_height_m, refine_max_height_m].
  double vantage_height_m() const;
  const TargetCandidates& candidates() const { return candidates_; }
  // The shorter side a top needs for the gear with its margin each side (gear_fit_margin_m).
  double min_top_short_m() const { return cfg_.gear_width_m + 2.0 * cfg_.gear_fit_margin_m; }
  double opening_width_m() const override { return 0; }
  double opening_height_m() const override { return 0; }

  // Yaw nearest to from_yaw_rad that squares the gear to the platform; false if no accepted
  // waypoint carried a platform yaw.
  bool gear_yaw(double from_yaw_rad, double& out_rad) const {
    return yaw_.gear_yaw(from_yaw_rad, cfg_.gear_yaw_robust, out_rad);
  }

 private:
  void reset_medians();
  // Forgets what the target being refined taught (estimate, size, yaw, climbs, seed state);
  // the candidates stay.
  void forget_target();
  // Refinement with choose_target: the view is of the chosen top (near the running mean, or the
  // seed before one), not of another in the frame.
  bool of_chosen_top(const VisionWaypoint& w) const;
  // At the stable estimate: true if the gear fits the top (or no check is asked for). False
  // while no size is known yet (refinement goes on), or when the top is refused: the search
  // goes on (or, without choose_target, the vehicle holds with outcome refused).
  bool gear_fits(const AutonomyInput& in);
  // Refinement: the view was taken farther aside than max_view_offset_m (a cut view).
  bool seen_from_aside(const VisionWaypoint& w) const;
  // The view's footprint covers only part of the top (max_fragment_bias_m; false when off or
  // the view has no footprint).
  bool fragment(double long_m, double short_m) const;
  // Restarts the statistics when a waypoint already taken is, by the top's size known now, a
  // fragment; true if it did.
  bool drop_fragments();
  void restart_estimate();
  // After a vision loss on the detection seed alone: start the seed ring (true if started).
  bool start_seed_ring(const AutonomyInput& in);
  bool next_ring_point(double xy[2]);
  void run_approach(const AutonomyInput& in);
  void run_final_descent(const AutonomyInput& in);
  // Relaxed drop rule (drop_relax_after_s): mean offset over drop_settle_s and predicted offset.
  bool gust_lull(const AutonomyInput& in) const;

  LandingConfig cfg_;
  // The accepted waypoints' x, y and heights: the final estimate is their median (height
  // always, lateral with median_xy). A few views per run are far off (the top cut by the frame
  // in one exposure of the pair) while most agree within millimetres: the median ignores them.
  ScalarMedian x_med_, y_med_, z_med_;
  PlatformYaw yaw_;
  // The top's size from every view of this mission, and the footprint sides of the waypoints
  // in the statistics (0: the view had none), in the order taken.
  TopSize top_size_;
  // choose_target: the tops detection saw, and the one chosen (-1: none yet).
  TargetCandidates candidates_;
  int chosen_ = -1;
  bool named_ = false;
  double named_xy_m_[2] = {0, 0};
  // Cut views (refine_view_fill): this many of the target in a row from the vantage point,
  // with no whole view between, and the vantage climbs by kClimbFactor.
  static constexpr std::uint32_t kCutViewsToClimb = 5;
  static constexpr double kClimbFactor = 1.25;
  static constexpr double kLossClimbFactor = 1.5;  // at a vision loss in refinement
  std::uint32_t cut_views_ = 0;
  bool size_wait_ = false;  // the stable estimate waits for the top's size (gear_fit_margin_m)
  double climb_scale_ = 1.0;
  static constexpr std::uint32_t kTakenCap = ScalarMedian::kCap;
  double taken_long_m_[kTakenCap] = {}, taken_short_m_[kTakenCap] = {};
  std::uint32_t taken_n_ = 0;
  // The statistics hold only detection waypoints, seen from the search line (with
  // max_view_offset_m): the first near view restarts them.
  bool seed_only_ = false;
  // Seed ring (seed_ring_radius_m): where the vehicle was when the seed was taken, the ring's
  // first direction, and the next ring point (kSeedRingPoints: the ring is flown).
  static constexpr std::uint32_t kSeedRingPoints = 6;
  double seed_from_m_[2] = {0, 0};
  double ring_start_rad_ = 0;
  std::uint32_t ring_idx_ = kSeedRingPoints;
  // Approach: the heading the gear is squared at, the radial offset inside the drop
  // tolerance since, and the first tick at the threshold height.
  double approach_yaw_rad_ = 0;
  std::uint64_t drop_ok_since_us_ = 0;
  bool drop_ok_ = false;
  std::uint64_t at_threshold_since_us_ = 0;
  bool at_threshold_ = false;
};

}  // namespace autonomy
