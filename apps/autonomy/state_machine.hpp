// Autonomy state machine (paper section 3.4): detection, refinement, approach, for landing
// on an elevated platform and for flying through a wall opening (ingress).
//
// Pure logic. The autonomy app calls tick() at 20 Hz with the vehicle state, feeds vision
// waypoints through on_waypoint() and operator commands through command(); it publishes the
// output (setpoint, motor and touchdown-monitor requests) and drains the event queue.
//
// Safe responses (docs/autonomy.md):
//   operator abort        -> kAbort: climb abort_climb_m (at least to safe_alt_m) over the
//                            present position, then kHold. outcome = aborted.
//   pose lost (airborne)  -> kEmergencyLand: control flies level at a reduced thrust (blind
//                            descent) with the touchdown monitor armed; the motors are cut at
//                            contact. If the pose returns first: kHold.
//   vision lost (refine)  -> back over the running mean to regain the view; a second loss
//                            in a row -> kAbort.
//   phase timeout         -> kAbort (detection timeout: kHold with outcome no_target).
//   final-descent timeout -> kAbort (no contact seen: never cut the motors blind in the air).
//   contact in approach   -> the touchdown monitor is armed for the whole approach (the
//                            vehicle is over the platform and descending): a detection cuts
//                            the motors and ends in kTouchdown, outcome landed, with an event
//                            saying it came early.
#pragma once

#include <cmath>
#include <cstdint>

#include "refinement.hpp"

namespace autonomy {

enum class Mode : std::uint8_t {
  kIdle = 0,          // on the ground, motors off
  kTakeoff = 1,
  kHold = 2,          // hover at a held point, waiting for a command
  kDetection = 3,     // flying the search pattern
  kRefinement = 4,
  kApproach = 5,      // landing: above the estimate, descending inside the radial tolerance
  kFinalDescent = 6,  // landing: fast drop, touchdown monitor armed
  kTouchdown = 7,     // touchdown detected, motors being cut
  kMotorsOff = 8,     // landed, motors off (terminal until a new takeoff)
  kAbort = 9,
  kEmergencyLand = 10,
  kLandHere = 11,     // operator "land here": descend at v_des, monitor armed
  kIngressAlign = 12, // ingress: in front of the opening on its normal
  kIngressTransit = 13,
  kIngressDone = 14,  // holding beyond the opening
};
const char* to_string(Mode m);

enum class Mission : std::uint8_t { kLanding = 0, kIngress = 1 };

enum class Outcome : std::uint8_t {
  kNone = 0,
  kLanded = 1,
  kAborted = 2,
  kNoTarget = 3,
  kRefused = 4,   // ingress: the opening does not fit the vehicle
  kPassed = 5,    // ingress: through the opening and holding beyond
  kTimeout = 6,
  kEmergency = 7, // landed blind after pose loss
};
const char* to_string(Outcome o);

enum class Command : std::uint8_t { kTakeoff = 2, kStart = 3, kAbort = 4, kHold = 5, kLandHere = 6 };

constexpr std::uint32_t kMaxSearchPoints = 16;

struct AutonomyConfig {
  Mission mission = Mission::kLanding;
  double takeoff_alt_m = 1.5;
  double takeoff_timeout_s = 15;
  double arrive_tol_m = 0.10;
  // Search pattern: world-frame points flown in order (and repeated) until a detection.
  std::uint32_t search_count = 0;
  double search_m[kMaxSearchPoints][3] = {};
  double search_yaw_rad = 0;
  double detection_timeout_s = 60;
  // Refinement.
  RefineConfig refine;
  double refine_height_m = 1.0;  // landing: vantage height above the estimate
  double refine_dwell_s = 1.0;   // time at a vantage point before the next draw
  // Landing: the setpoint moves to each vantage point at this speed (0: it jumps there). A
  // jump makes the position loop accelerate to 0.3-0.6 m/s and tilt; views taken so are
  // 60-90 mm off on platforms a/b (campaign 20 at a1a48b3: waypoint error p50 63 mm, 7-14 mm
  // below 0.1 m/s), where vision_eval's slow constant-speed pass gives 2-8 mm.
  double refine_speed_mps = 0;
  // Consecutive frames from one vantage point share their errors; at most this many
  // waypoints are taken per vantage point so the mean averages over viewpoints.
  std::uint32_t max_per_vantage = 3;
  // Landing: a refinement waypoint seen from farther aside than this (vehicle to waypoint,
  // horizontal) is not used (0: no gate). Views from aside cut the top at the frame border
  // and bias the aim point toward the camera (vision_eval --track: 2-3 mm within 0.2 m,
  // 70-170 mm p95 beyond 0.25 m). The detection waypoints, seen from the search line, then
  // only seed the first vantage point: the first near view restarts the statistics.
  double max_view_offset_m = 0;
  // Landing: before the drop, yaw the vehicle so the gear's square (feet at +-w, +-w in body
  // x/y) is square to the top's sides. Platform c is 0.216 m wide for a 0.15 m gear: square it
  // leaves 33 mm to each edge, at 45 degrees 2 mm. The drop waits for yaw within yaw_tol_rad.
  // Landing: like ingress_max_dv_mps, a waypoint is used only if the vehicle velocity at its
  // pair's two exposures agrees within this (0: no check).
  double landing_max_dv_mps = 0;
  // Landing refinement: a waypoint is used only if the vehicle's horizontal speed at both of
  // its pair's exposures is at most this (0: no check). Views taken faster are the ones still
  // off by 60-100 mm with constant-speed legs (campaign 20: the deceleration from the search
  // line into the first leg).
  double landing_max_speed_mps = 0;
  // Landing: the final lateral estimate is the per-axis median of the accepted waypoints
  // (false: their mean, the paper's). A few views per run are 50-150 mm off (a top cut by the
  // frame in one of the pair's exposures) while most are within 5 mm: the median ignores them.
  bool median_xy = false;
  // Landing: after a vision loss while the estimate still holds only the detection seed (no
  // near view accepted), the next vantage points are kSeedRingPoints on a circle of this
  // radius around the seed, instead of draws (0: off). A seed 0.2 m off with draws that stayed
  // on its far side kept the top cut by the frame border in every view (at_edge) until the
  // second loss aborted (seed 64 b_run10). The ring starts beyond the seed as seen from where
  // the vehicle was when it was taken (a cut view aims toward the camera) and goes round.
  double seed_ring_radius_m = 0;
  bool align_gear_yaw = false;
  // Landing: the platform yaw the gear is squared to is the circular medoid of the accepted
  // waypoints' yaws (4 x yaw: a rectangle repeats every pi/2), averaged over the views within
  // 10 degrees of it, instead of the circular mean of all. Vision's footprint yaw is multi-modal
  // (seed 3 run 5 on platform c, true 47.6 deg: most views 47-50, others 4-8, 65, 79 deg): the
  // mean was 17 deg off, and 11 mm of estimate error with 17 deg of yaw put a foot over the edge.
  bool gear_yaw_robust = false;
  double yaw_tol_rad = 0.05;
  double refinement_timeout_s = 60;
  double vision_loss_timeout_s = 5;
  double waypoint_max_age_s = 1.0;
  std::uint64_t rng_seed = 1;
  // Approach (landing).
  double radial_tol_m = 0.05;
  // The fast drop starts only once the radial offset has stayed inside drop_radial_tol_m for
  // drop_settle_s: the gear of the small platform (c) has about 12 mm to its edge.
  double drop_radial_tol_m = 0.008;
  double drop_settle_s = 0.5;
  // Gusts: the position loop holds the vehicle 20-25 mm (p50) from the estimate and the strict
  // rule above is never met (gusty seed 21: 4 of 20 runs timed out in approach). After waiting
  // drop_relax_after_s at the threshold height (0: never), the drop may also start when the
  // MEAN offset over the last drop_settle_s is inside drop_radial_tol_m and the offset
  // predicted drop_predict_s ahead (position + velocity x drop_predict_s: where the short drop,
  // which cannot correct laterally, takes the gear) is inside drop_gust_tol_m (a gust lull).
  double drop_relax_after_s = 0;
  double drop_gust_tol_m = 0.015;
  double drop_predict_s = 0.25;
  double v_des_mps = 0.3;
  double threshold_height_m = 0.25;  // above the estimate: start of the fast final drop
  double drop_speed_mps = 1.5;
  double drop_below_m = 0.5;         // final setpoint this far below the estimated top
  double approach_timeout_s = 40;
  double final_descent_timeout_s = 5;
  // Abort and pose loss.
  double abort_climb_m = 0.5;
  double safe_alt_m = 1.0;
  double abort_timeout_s = 15;
  double pose_loss_timeout_s = 0.3;
  // Ingress.
  double ingress_yaw_rad = 0;        // heading with the forward camera facing the wall
  double wall_standoff_m = 1.5;      // refinement / alignment distance in front of the wall
  double vehicle_width_m = 0.45;
  double vehicle_height_m = 0.20;
  double fit_margin_m = 0.05;        // each side
  double beyond_m = 1.0;             // hold point past the wall plane
  double transit_speed_mps = 0.4;
  double corridor_tol_m = 0.05;      // lateral/vertical error allowed while advancing
  double ingress_timeout_s = 40;
  // Ingress pass gate (0: off, the carrot flies straight through). Gusts swing the vehicle
  // +-50 mm across the centre line with a ~3 s period (gusty seeds 21 and 41: lateral error in
  // transit p50 12, p95 53 mm), while an opening that fits has 20-50 mm a side. The transit
  // waits with the sphere's front pass_hold_m before the wall plane until a lull: the error and
  // the error predicted kPassPredictS ahead (position + velocity) inside pass_tol_frac of the
  // measured margin on each side (at most corridor_tol_m), and so is the drift until the
  // carrot reaches the plane. From such a lull the error 1 s later (about the time to the
  // plane) was p95 23-26 mm, against 44 mm unconditioned (tolerance 10-15 mm). After the commit and until the vehicle
  // can no longer stop before the plane, an error or predicted error beyond the whole margin
  // backs the carrot off to the hold point to wait again; in the plane it never stops.
  double pass_hold_m = 0;
  double pass_tol_frac = 0.5;
  // Ingress refinement sweep: vantage points alternate sides of the running mean along the
  // wall, at least sweep_min_m and at most sweep_max_m from it (the opening stays in view at
  // the standoff), flown at sweep_speed_mps so that every frame pair has a baseline across the
  // forward camera's axis.
  double sweep_min_m = 0.12;
  double sweep_max_m = 0.25;
  double sweep_speed_mps = 0.25;
  // Ingress detection: the setpoint moves along the search line at this speed (0: it jumps to
  // each search point and the position loop flies there at control's 1 m/s). At 1 m/s and
  // 10 Hz vision the wall moves ~37 px between processed frames and too few features stay
  // tracked across the opening for a block of outliers (campaign seed 8: 4 of 27 fitting
  // openings never detected; at 0.3 m/s 2 of those 4 passed).
  double search_speed_mps = 0;
  // Forward camera's view per metre of range (tan of half the field of view, = half the image
  // size / focal length) and the wall kept in view around the opening: the standoff grows and
  // the sweep shrinks so that the measured opening and its frame stay in the image.
  double view_tan_half_w = 0.48;
  double view_tan_half_h = 0.36;
  double view_margin_m = 0.12;
  // A pose source with latency puts every frame's pose v x latency behind the vehicle; the
  // pair's baseline then errs by (v_cur - v_ref) x latency, which is the wall-depth (scale)
  // error of the waypoint (SIL: the sweep's turnarounds gave -5 % .. +10 % width and depth).
  // Ingress waypoints are used only when the vehicle's velocity at the two exposures agrees
  // within this (0: off). Off in the flight table since the camera interpolates each frame's
  // pose at its exposure (1a60839, after this gate): the error is gone (SIL 60 cm seed 29, 3000
  // pairs: depth and width error no larger at 0.6 m/s change than at 0.1), and the sweep, whose
  // pairs span its turnarounds, had 85-90 % of its views thrown away (refinement timeouts).
  double ingress_max_dv_mps = 0;
  // Ingress: an opening waypoint farther ahead of the vehicle (along the heading) than this is
  // not on the wall in front of it and is dropped (0: off). Vision once took the room's back
  // wall behind a 0.93 m opening for the wall and put the opening 4.7 m ahead, 2.9 m behind
  // the real wall: the vantage point in front of it was past the wall (campaign seed 8 run 4).
  double ingress_max_range_m = 0;
  // Ingress: the opening's centre and size come from the median of each edge's position over
  // the accepted waypoints (left/right along the wall, top/bottom in height; the depth is the
  // median along the heading) instead of the mean centre and the median width/height. A view
  // with one edge on the room behind the opening shrinks the box from that side only (always
  // inwards: 10-60 px in ~10 % of views per edge, ingress_eval --verbose); it moves the mean
  // centre by half the error and, taking one of two edges, pulls the width/height median low
  // (campaign seed 8 run 11: 0.571 m opening measured 0.528 m high and refused). Not a table
  // key: false only in the tests of the old rule.
  bool ingress_edge_median = true;
};

// Median of up to kCap samples (opening width/height): a few frames with an edge on the
// room behind the opening must not move the size the fit check uses. Fixed storage.
class ScalarMedian {
 public:
  static constexpr std::uint32_t kCap = 128;
  void reset() { n_ = 0; }
  void add(double v);  // beyond kCap the oldest samples are overwritten
  std::uint32_t n() const { return n_ < kCap ? n_ : kCap; }
  double median() const;  // 0 when empty
  double mad() const;     // median absolute deviation from the median; 0 when empty

 private:
  double v_[kCap] = {};
  mutable double scratch_[kCap] = {};
  std::uint32_t n_ = 0;
};

struct AutonomyInput {
  std::uint64_t now_us = 0;
  bool pose_valid = false;
  double position_m[3] = {0, 0, 0};
  double yaw_rad = 0;
  bool touchdown_detected = false;
};

struct VisionWaypoint {
  std::uint64_t time_us = 0;  // exposure time of the frame it came from
  std::uint64_t ref_time_us = 0;  // exposure time of the pair's reference frame (0: unknown)
  double position_m[3] = {0, 0, 0};
  bool has_size = false;      // ingress: opening size measured
  double width_m = 0;
  double height_m = 0;
  // Landing: direction of a side of the platform top (world yaw; the top is a rectangle, so
  // the value is defined modulo pi/2).
  bool has_platform_yaw = false;
  double platform_yaw_rad = 0;
};

struct AutonomyOutput {
  Mode mode = Mode::kIdle;
  bool motors_enabled = false;   // false: motors off / cut
  bool control_active = false;   // position control engaged (else idle thrust)
  bool blind_descent = false;    // pose lost: level attitude at reduced thrust
  bool touchdown_armed = false;
  double setpoint_m[3] = {0, 0, 0};
  double yaw_rad = 0;
  double max_speed_z_mps = 0;    // 0 = controller default
  // Ingress align and transit: control holds the line with its precise lateral gains (gusts
  // swing the vehicle +-50 mm at the table's, 20-50 mm a side is all a fitting opening leaves).
  bool precise_xy = false;
};

struct AutonomyEvent {
  std::uint16_t id = 0;
  std::uint8_t severity = 0;  // 0 debug, 1 info, 2 error, 3 critical
  char text[96] = {0};
};

// Event ids (also in autonomy_msgs.hpp's docs).
enum EventId : std::uint16_t {
  kEvTransition = 10,
  kEvCmdRejected = 11,
  kEvWaypointRejected = 12,
  kEvTimeout = 13,
  kEvPoseLost = 14,
  kEvVisionLost = 15,
  kEvEstimate = 16,
  kEvNoFit = 17,
  kEvOutcome = 18,
  kEvEarlyContact = 19,  // touchdown detected in approach (before the final drop)
};

class StateMachine {
 public:
  static constexpr std::uint32_t kEventQueue = 16;

  explicit StateMachine(const AutonomyConfig& cfg = AutonomyConfig{});
  void configure(const AutonomyConfig& cfg);
  static bool config_valid(const AutonomyConfig& cfg, const char** why);

  // Returns false (and queues an event) if the command is not allowed in this mode.
  bool command(Command c, const AutonomyInput& in);
  void on_waypoint(const VisionWaypoint& w, std::uint64_t now_us);
  const AutonomyOutput& tick(const AutonomyInput& in);

  Mode mode() const { return out_.mode; }
  Outcome outcome() const { return outcome_; }
  const AutonomyOutput& output() const { return out_; }
  const WaypointStats& stats() const { return stats_; }
  const ScalarMean& width() const { return width_; }
  const ScalarMean& height() const { return height_; }
  // Ingress: the measured opening size (median of the accepted waypoints' edges).
  double opening_width_m() const;
  double opening_height_m() const;
  // Ingress pass gate: times the vehicle backed off from the wall after committing.
  std::uint32_t pass_backoffs() const { return pass_backoffs_; }
  bool pass_committed() const { return pass_committed_; }
  // Final estimate frozen at the end of refinement (valid once approach started).
  bool final_estimate(double out_m[3]) const;
  std::uint64_t mode_entry_us() const { return mode_entry_us_; }
  std::uint32_t waypoints_ignored() const { return waypoints_ignored_; }
  // Ingress waypoints not used because the velocity changed between the pair's exposures.
  std::uint32_t waypoints_unsteady() const { return waypoints_unsteady_; }
  std::uint32_t waypoints_out_of_range() const { return waypoints_out_of_range_; }
  std::uint32_t waypoints_aside() const { return waypoints_aside_; }
  // Landing refinement waypoints not used because the vehicle was faster than
  // landing_max_speed_mps at one of the pair's exposures.
  std::uint32_t waypoints_fast() const { return waypoints_fast_; }
  // Waypoints older than waypoint_max_age_s; ingress waypoints without an opening size;
  // refinement waypoints past max_per_vantage at one vantage point.
  std::uint32_t waypoints_too_old() const { return waypoints_too_old_; }
  std::uint32_t waypoints_no_size() const { return waypoints_no_size_; }
  std::uint32_t waypoints_vantage_full() const { return waypoints_vantage_full_; }
  // Zero the waypoint and event-drop counters (the app's RESET_COUNTERS); flight state is kept.
  void reset_counters();
  // Vehicle velocity at time t (mission clock) from the recent positions, m/s; false when t is
  // outside the kept history.
  bool velocity_at(std::uint64_t t_us, double v_mps[3]) const;

  std::uint32_t pending_events() const { return ev_count_; }
  bool pop_event(AutonomyEvent& e);
  std::uint32_t events_dropped() const { return ev_dropped_; }

 private:
  void enter(Mode m, const AutonomyInput& in, const char* why);
  void emit(std::uint16_t id, std::uint8_t sev, const char* fmt, ...);
  void finish(Outcome o);
  double mode_time_s(const AutonomyInput& in) const;
  bool arrived(const AutonomyInput& in, double tol_m) const;
  void set_sp(double x, double y, double z, double yaw);
  bool airborne() const;

  void run_takeoff(const AutonomyInput& in);
  void run_detection(const AutonomyInput& in);
  void run_refinement(const AutonomyInput& in);
  void run_approach(const AutonomyInput& in);
  void run_final_descent(const AutonomyInput& in);
  void run_abort(const AutonomyInput& in);
  void run_emergency(const AutonomyInput& in);
  void run_land_here(const AutonomyInput& in);
  void run_align(const AutonomyInput& in);
  void run_transit(const AutonomyInput& in);
  void ramp_to_vantage(const AutonomyInput& in, double speed_mps, double yaw_rad);
  // Setpoint travel this tick at speed_mps (at most 0.2 s worth after a late tick).
  double tick_step_m(const AutonomyInput& in, double speed_mps) const;
  // Refinement moves the setpoint along a leg to vantage_m_ (ingress always, landing with
  // refine_speed_mps > 0) instead of jumping to the vantage point.
  bool ramped_legs() const { return cfg_.mission == Mission::kIngress || cfg_.refine_speed_mps > 0; }
  // Ingress: the waypoint lies ahead of the newest vehicle position along the heading, no
  // farther than ingress_max_range_m.
  bool ingress_in_range(const VisionWaypoint& w) const;
  // Ingress detection flies the search line at search_speed_mps (a moving setpoint).
  bool ramped_search() const { return cfg_.mission == Mission::kIngress && cfg_.search_speed_mps > 0; }
  // Ingress: standoff and largest sweep offset that keep the measured opening in view.
  double sweep_cap_m();
  void next_vantage(const AutonomyInput& in);
  void begin_approach(const AutonomyInput& in);
  bool check_pose(const AutonomyInput& in);
  void record_position(const AutonomyInput& in);
  // Ingress: the pair's baseline is free of the pose latency's error (equal velocities).
  bool steady_pair(const VisionWaypoint& w, double max_dv_mps) const;
  // Landing: horizontal speed at both exposures of the pair within max_speed_mps.
  bool slow_pair(const VisionWaypoint& w, double max_speed_mps) const;

  AutonomyConfig cfg_;
  AutonomyOutput out_;
  Outcome outcome_ = Outcome::kNone;
  WaypointStats stats_;
  ScalarMean width_, height_;
  ScalarMedian width_med_, height_med_;
  // Ingress: each edge's position (along the wall tangent, or height) and the depth along the
  // heading, per accepted waypoint with a size (ingress_edge_median).
  ScalarMedian edge_lo_, edge_hi_, edge_bottom_, edge_top_, depth_med_;
  void reset_ingress_edges() { edge_lo_.reset(); edge_hi_.reset(); edge_bottom_.reset(); edge_top_.reset(); depth_med_.reset(); }
  void add_ingress_edges(const VisionWaypoint& w);
  // Centre from the edge medians; false without any sized waypoint.
  bool ingress_edge_centre(double out_m[3]) const;
  ScalarMedian z_med_;  // landing: heights of the accepted waypoints (the final height is their median)
  ScalarMedian x_med_, y_med_;  // landing: their x and y (the final lateral estimate with median_xy)
  void reset_landing_medians() { z_med_.reset(); x_med_.reset(); y_med_.reset(); }
  double vantage_m_[3] = {0, 0, 0};  // ingress: sweep target (the setpoint ramps towards it)
  double sweep_side_ = 1.0;          // ingress: side of the mean the next vantage point is on
  double standoff_m_ = 1.5;          // ingress: distance from the wall for this opening's size
  double backoff_m_ = 0;             // ingress: added to the standoff after a vision loss
  // A vision loss in ingress refinement backs off this far from the wall: an opening larger
  // than first measured (a partial box at detection) may not fit the view at the standoff.
  static constexpr double kVisionLossBackoffM = 0.4;
  // Ingress: a leg whose travel along the camera's axis exceeds this times its travel across it
  // gives vision no reference frame (vision's ingress.max_axial_baseline_ratio).
  static constexpr double kBlindLegAxialRatio = 0.5;
  // Ingress: the opening fills at most this fraction of the view's height. A large opening in
  // a sparsely textured wall otherwise out-features the wall (the room behind it becomes the
  // dominant plane) and is not found: ingress_eval on a 0.93 m opening in a 0.74-contrast
  // gravel wall, detected in 1/12 views at 1.8 m (fill 0.72), 7/12 at 2.2 m, 12/12 at 2.6 m.
  static constexpr double kMaxViewFill = 0.55;
  Rng rng_;
  std::uint64_t mode_entry_us_ = 0;
  std::uint64_t last_tick_us_ = 0;
  std::uint64_t last_waypoint_us_ = 0;  // arrival (mission time) of the last accepted waypoint
  std::uint64_t pose_lost_since_us_ = 0;
  bool pose_lost_ = false;
  std::uint32_t search_idx_ = 0;
  std::uint64_t vantage_arrive_us_ = 0;
  bool vantage_arrived_ = false;
  std::uint32_t vision_strikes_ = 0;
  std::uint32_t vantage_taken_ = 0;
  bool new_waypoint_ = false;
  bool have_final_ = false;
  double final_m_[3] = {0, 0, 0};
  double transit_s_m_ = 0;   // progress along the ingress line
  // Ingress pass gate (pass_hold_m): committed to the pass from the hold point, back-off count.
  bool pass_committed_ = false;
  std::uint32_t pass_backoffs_ = 0;
  // Horizon of the lull prediction: 10 Hz truth of gusty seeds 21/41, position + velocity
  // predicts the cross-track error 0.3 s ahead within 11 mm p95 (0.5 s: 23 mm).
  static constexpr double kPassPredictS = 0.3;
  // Once committed, a back-off is still possible while the sphere's front is more than this
  // short of the wall plane: from the hold point the vehicle is slow there (< 0.3 m/s) and the
  // retreating carrot stops it ~5 cm on, where only an error 30 mm beyond the margin touches.
  static constexpr double kPassStopM = 0.07;
  // The commit is judged with the vehicle at the hold point (along-track), not on its way.
  static constexpr double kPassAtHoldM = 0.10;
  // Ingress transit: the carrot's along-line target this tick and whether it may advance.
  bool pass_gate(const AutonomyInput& in, double along_m, double cross_m, double vert_m);
  double pass_margin_m(bool vertical) const;  // measured per-side margin (fit size - vehicle) / 2
  // The vehicle's radius as the pass sees it (the larger half-size) and the carrot's
  // along-line position of the hold point: the sphere's front pass_hold_m before the wall plane.
  double vehicle_radius_m() const { return 0.5 * std::fmax(cfg_.vehicle_width_m, cfg_.vehicle_height_m); }
  double pass_hold_s_m() const { return standoff_m_ - vehicle_radius_m() - cfg_.pass_hold_m; }
  std::uint64_t drop_ok_since_us_ = 0;  // approach: radial offset inside drop tolerance since
  bool drop_ok_ = false;
  std::uint64_t at_threshold_since_us_ = 0;  // approach: first tick at the threshold height
  bool at_threshold_ = false;
  // Relaxed drop rule (drop_relax_after_s): mean offset over drop_settle_s and predicted offset.
  bool gust_lull(const AutonomyInput& in) const;
  std::uint32_t waypoints_ignored_ = 0;
  std::uint32_t waypoints_unsteady_ = 0;
  std::uint32_t waypoints_out_of_range_ = 0;  // ingress: beyond ingress_max_range_m ahead (or behind)
  std::uint32_t waypoints_aside_ = 0;   // landing refinement: seen from beyond max_view_offset_m
  std::uint32_t waypoints_fast_ = 0;    // landing refinement: vehicle faster than landing_max_speed_mps
  std::uint32_t waypoints_too_old_ = 0;
  std::uint32_t waypoints_no_size_ = 0;
  std::uint32_t waypoints_vantage_full_ = 0;
  bool seed_only_ = false;              // landing: the statistics hold only detection waypoints
  // Landing seed ring (seed_ring_radius_m): where the vehicle was when the seed was taken, the
  // ring's first direction, and the next ring point (kSeedRingPoints: the ring is flown).
  static constexpr std::uint32_t kSeedRingPoints = 6;
  double seed_from_m_[2] = {0, 0};
  double ring_start_rad_ = 0;
  std::uint32_t ring_idx_ = kSeedRingPoints;
  // Landing: start the seed ring after a vision loss (true if it started).
  bool start_seed_ring(const AutonomyInput& in);
  bool next_ring_point(double xy[2]);
  // The vision-loss clock does not run before this: landing's seed ring's planned end less one
  // loss timeout, and the planned end of an ingress leg mostly along the camera's axis
  // (kBlindLegAxialRatio, at sweep_speed_mps); sweep legs along the wall leave it alone.
  std::uint64_t hop_until_us_ = 0;
  // Landing: horizontal distance from the newest recorded vehicle position to the waypoint.
  bool seen_from_aside(const VisionWaypoint& w) const;
  // Landing: platform yaw from the accepted waypoints (circular mean of 4 x yaw: a rectangle
  // repeats every pi/2). Fixed storage.
  double yaw4_c_ = 0, yaw4_s_ = 0;
  std::uint32_t yaw_n_ = 0;
  // 4 x yaw of the accepted waypoints, wrapped to (-pi, pi] (gear_yaw_robust); beyond kYawCap
  // the oldest are overwritten.
  static constexpr std::uint32_t kYawCap = 128;
  double yaw4_[kYawCap] = {};
  // Robust platform direction (4 x yaw, rad) from yaw4_: the medoid, refined by the circular
  // mean of the samples within kYawInlier4Rad of it.
  double robust_yaw4() const;
  static constexpr double kYawInlier4Rad = 4.0 * 10.0 * 3.14159265358979323846 / 180.0;
  double approach_yaw_rad_ = 0;
  void reset_platform_yaw() { yaw4_c_ = yaw4_s_ = 0; yaw_n_ = 0; }
public:
  // Landing: yaw nearest to from_yaw_rad that squares the gear to the platform; false if no
  // waypoint carried a platform yaw.
  bool gear_yaw(double from_yaw_rad, double& out_rad) const;
private:
  // Recent positions (one per tick: 6.4 s at 20 Hz) for the velocity at a frame's exposure.
  static constexpr std::uint32_t kPosRing = 128;
  struct PosSample {
    std::uint64_t t_us = 0;
    double p_m[3] = {0, 0, 0};
  };
  PosSample pos_[kPosRing];
  std::uint32_t pos_head_ = 0, pos_n_ = 0;  // pos_head_: next slot to write
  AutonomyEvent ev_[kEventQueue];
  std::uint32_t ev_head_ = 0, ev_count_ = 0, ev_dropped_ = 0;
};

}  // namespace autonomy
