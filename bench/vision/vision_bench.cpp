// Vision speed benchmarks (make bench -> build/bench/vision.json).
//   VISION_LandingPipeline_640x480: the whole per-frame pipeline (extract, track, reference
//     selection, two planes, LK refinement, alignment, decomposition, waypoint), one thread.
//   VISION_BaselineOpenCV_640x480: ORB (1000 features) on the current frame, brute-force
//     Hamming matching against the reference frame, two cv::findHomography RANSAC calls,
//     cv::decomposeHomographyMat and the same waypoint maths, on the same frames.
// Both report p50_ms / p99_ms over per-frame wall times, cpu_p50_ms / cpu_p99_ms over the
// same frames' thread CPU times (less sensitive to a loaded machine: preemption is not
// counted), and their waypoint accuracy on the rendered truth (lateral_p95_m, height_p95_m,
// valid_fraction). The baseline, which runs second, also reports pipeline_over_baseline_p50
// and pipeline_over_baseline_cpu_p50 (target <= 0.5) when the pipeline ran in this process.
#include <benchmark/benchmark.h>

#include "bench_main.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <ctime>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "eval_core.hpp"
#include "pipeline.hpp"

namespace {

using vision::synth::PairGenerator;

struct Sequence {
  std::vector<cv::Mat> frames;
  std::vector<vision::VehiclePose> truth, meas;
  vision::CameraModel cam;
  vision::synth::PlatformSpec spec;
  vision::synth::Scene scene;
};

// A straight pass at 1.5 m over the platform, 2 cm per frame (0.6 m/s at 30 Hz).
const Sequence& sequence() {
  static Sequence s = [] {
    Sequence q;
    q.spec = vision::synth::platform_for("landing_a");
    q.cam = vision::synth::eval_camera();
    q.scene = vision::synth::landing_scene(0, 0, q.spec.sx_m, q.spec.sy_m, q.spec.height_m);
    vision::synth::RenderOptions o;
    o.supersample = 2;
    cv::RNG rng(3);
    for (int i = 0; i < 24; ++i) {
      vision::VehiclePose v;
      v.p_w = Eigen::Vector3d(-0.25 + 0.02 * i, 0.1 - 0.004 * i, 1.5);
      v.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.01 * std::sin(0.5 * i), Eigen::Vector3d::UnitX()));
      o.seed = 100 + i;
      q.frames.push_back(vision::synth::render(q.scene, q.cam, v, o));
      q.truth.push_back(v);
      vision::VehiclePose m = v;
      m.p_w += Eigen::Vector3d(rng.gaussian(0.0005), rng.gaussian(0.0005), rng.gaussian(0.0005));
      q.meas.push_back(m);
    }
    return q;
  }();
  return s;
}

double thread_cpu_ms() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// Per-frame wall and CPU time of one frame (both clocks read around the same call).
struct FrameTimer {
  std::chrono::steady_clock::time_point t0;
  double c0 = 0;
  void start() { c0 = thread_cpu_ms(); t0 = std::chrono::steady_clock::now(); }
  void stop(std::vector<double>& ms, std::vector<double>& cpu) const {
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = thread_cpu_ms();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    cpu.push_back(c1 - c0);
  }
};

// Pipeline figures of this process, for the ratio the baseline reports (-1: not run).
double g_pipeline_p50_ms = -1, g_pipeline_cpu_p50_ms = -1;
double g_ratio_line[4] = {-1, -1, -1, -1};  // pipeline p50, baseline p50, and their CPU p50s

void print_ratio() {
  const double* v = g_ratio_line;
  std::fprintf(stderr, "vision_bench: pipeline p50 %.3f ms / baseline p50 %.3f ms = %.3f (cpu %.3f / %.3f = %.3f)\n",
               v[0], v[1], v[1] > 0 ? v[0] / v[1] : -1.0, v[2], v[3], v[3] > 0 ? v[2] / v[3] : -1.0);
}

struct Acc {
  std::vector<double> ms, cpu, lat, hgt;
  int valid = 0, total = 0;
  void add_truth(const Sequence& s, int cur, const Eigen::Vector3d& wp, const Eigen::Vector3d& aim_px, double h) {
    vision::synth::RenderedPair p;
    p.pose2 = s.truth[static_cast<std::size_t>(cur)];
    vision::VisionResult r;
    r.valid = true;
    r.waypoint_w = wp;
    r.aim_px = aim_px;
    r.platform_height_m = h;
    vision::synth::ErrStats st;
    if (vision::synth::add_result(r, p, s.cam, s.spec.height_m, st)) {
      lat.push_back(st.lateral[0]);
      hgt.push_back(st.height[0]);
    }
  }
  void report(benchmark::State& state) {
    state.counters["p50_ms"] = vision::synth::percentile(ms, 0.50);
    state.counters["p99_ms"] = vision::synth::percentile(ms, 0.99);
    state.counters["cpu_p50_ms"] = vision::synth::percentile(cpu, 0.50);
    state.counters["cpu_p99_ms"] = vision::synth::percentile(cpu, 0.99);
    state.counters["lateral_p95_m"] = vision::synth::percentile(lat, 0.95);
    state.counters["height_p95_m"] = vision::synth::percentile(hgt, 0.95);
    state.counters["valid_fraction"] = total ? static_cast<double>(valid) / total : 0.0;
  }
};

void VISION_LandingPipeline_640x480(benchmark::State& state) {
  const Sequence& s = sequence();
  vision::VisionParams p;
  p.camera = s.cam;
  p.tracker.min_baseline_m = 0.12;
  vision::VisionPipeline pipe;
  if (!pipe.init(p, vision::Mode::kLanding)) {
    state.SkipWithError("pipeline init failed");
    return;
  }
  Acc acc;
  int i = 0;
  const int n = static_cast<int>(s.frames.size());
  for (auto _ : state) {
    if (i == 0) pipe.reset();
    vision::FrameIn in{&s.frames[static_cast<std::size_t>(i)], static_cast<std::uint64_t>(i) * 33333u,
                       s.meas[static_cast<std::size_t>(i)], true};
    FrameTimer ft;
    ft.start();
    const vision::VisionResult r = pipe.process_frame(in);
    ft.stop(acc.ms, acc.cpu);
    benchmark::DoNotOptimize(r.waypoint_w);
    // Accuracy counted once the reference window can reach the baseline.
    if (r.reason != vision::Reject::kNoReference && r.reason != vision::Reject::kSmallBaseline) {
      acc.total++;
      if (r.valid) {
        acc.valid++;
        acc.add_truth(s, i, r.waypoint_w, r.aim_px, r.platform_height_m);
        if (std::getenv("VISION_BENCH_DEBUG") && !acc.lat.empty())
          std::fprintf(stderr, "frame %d ref_dt=%llu n2=%d h=%.4f lat=%.4f base=%.3f\n", i,
                       static_cast<unsigned long long>(r.frame_time_us - r.ref_time_us), r.n_plane2_inliers,
                       r.platform_height_m, acc.lat.back(), r.baseline_m);
      }
    }
    i = (i + 1) % n;
  }
  acc.report(state);
  g_pipeline_p50_ms = vision::synth::percentile(acc.ms, 0.50);
  g_pipeline_cpu_p50_ms = vision::synth::percentile(acc.cpu, 0.50);
}

// Same maths as the pipeline after decomposition, with OpenCV doing the vision.
void VISION_BaselineOpenCV_640x480(benchmark::State& state) {
  const Sequence& s = sequence();
  const int n = static_cast<int>(s.frames.size());
  const int back = 8;  // same reach as the pipeline's reference (16 cm)
  cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  std::vector<std::vector<cv::KeyPoint>> kps(static_cast<std::size_t>(n));
  std::vector<cv::Mat> desc(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) orb->detectAndCompute(s.frames[static_cast<std::size_t>(i)], cv::noArray(), kps[static_cast<std::size_t>(i)], desc[static_cast<std::size_t>(i)]);
  cv::BFMatcher bf(cv::NORM_HAMMING, true);
  const cv::Matx33d K(s.cam.fx, 0, s.cam.cx, 0, s.cam.fy, s.cam.cy, 0, 0, 1);
  Acc acc;
  int i = back;
  for (auto _ : state) {
    FrameTimer ft;
    ft.start();
    std::vector<cv::KeyPoint> k2;
    cv::Mat d2;
    orb->detectAndCompute(s.frames[static_cast<std::size_t>(i)], cv::noArray(), k2, d2);
    const auto& k1 = kps[static_cast<std::size_t>(i - back)];
    std::vector<cv::DMatch> m;
    bf.match(desc[static_cast<std::size_t>(i - back)], d2, m);
    std::vector<cv::Point2f> p1, p2;
    for (const auto& d : m) { p1.push_back(k1[static_cast<std::size_t>(d.queryIdx)].pt); p2.push_back(k2[static_cast<std::size_t>(d.trainIdx)].pt); }
    bool ok = p1.size() >= 8;
    cv::Mat mask1, mask2, H1, H2;
    std::vector<cv::Point2f> q1, q2;
    if (ok) {
      H1 = cv::findHomography(p1, p2, cv::RANSAC, 1.5, mask1);
      ok = !H1.empty();
    }
    if (ok) {
      for (std::size_t k = 0; k < p1.size(); ++k)
        if (!mask1.at<uchar>(static_cast<int>(k))) { q1.push_back(p1[k]); q2.push_back(p2[k]); }
      ok = q1.size() >= 12;
    }
    if (ok) {
      H2 = cv::findHomography(q1, q2, cv::RANSAC, 1.5, mask2);
      ok = !H2.empty() && cv::countNonZero(mask2) >= 12;
    }
    Eigen::Vector3d wp = Eigen::Vector3d::Zero();
    Eigen::Vector3d aim_px = Eigen::Vector3d::Zero();
    double height = 0;
    if (ok) {
      std::vector<cv::Mat> Rs, ts, ns, Rf, tf, nf;
      cv::decomposeHomographyMat(H2, K, Rs, ts, ns);
      cv::decomposeHomographyMat(H1, K, Rf, tf, nf);
      Eigen::Matrix3d Rp;
      Eigen::Vector3d Tp;
      vision::relative_motion(s.meas[static_cast<std::size_t>(i - back)], s.meas[static_cast<std::size_t>(i)], s.cam, Rp, Tp);
      auto pick = [&](const std::vector<cv::Mat>& R, const std::vector<cv::Mat>& t, const std::vector<cv::Mat>& nn,
                      vision::PlaneMotion& out) {
        std::vector<vision::PlaneMotion> sols;
        for (std::size_t k = 0; k < R.size(); ++k) {
          vision::PlaneMotion pm;
          for (int a = 0; a < 3; ++a) {
            for (int b = 0; b < 3; ++b) pm.R(a, b) = R[k].at<double>(a, b);
            pm.t_over_d(a) = t[k].at<double>(a);
            pm.n(a) = nn[k].at<double>(a);
          }
          if (pm.n.z() > 0) sols.push_back(pm);  // plane in front of the camera
        }
        const int c = vision::choose_solution(sols.data(), static_cast<int>(sols.size()), Rp, Tp, 0.15, nullptr);
        if (c < 0) return false;
        out = sols[static_cast<std::size_t>(c)];
        return true;
      };
      vision::PlaneMotion pf, pp;
      ok = pick(Rf, tf, nf, pf) && pick(Rs, ts, ns, pp);
      if (ok) {
        const double sc = vision::scale_from_pose(s.meas[static_cast<std::size_t>(i - back)], s.meas[static_cast<std::size_t>(i)], s.cam);
        const vision::CamPlane fl = vision::plane_in_cam2(pf.R, pf.t_over_d.normalized(), pf.n * pf.t_over_d.norm(), sc);
        const vision::CamPlane pl = vision::plane_in_cam2(pp.R, pp.t_over_d.normalized(), pp.n * pp.t_over_d.norm(), sc);
        double u = 0, v = 0;
        int c = 0;
        for (std::size_t k = 0; k < q2.size(); ++k)
          if (mask2.at<uchar>(static_cast<int>(k))) { u += q2[k].x; v += q2[k].y; ++c; }
        u /= c; v /= c;
        aim_px = Eigen::Vector3d(u, v, 1);
        const vision::Point2 nq = vision::undistort_normalise(s.cam, u, v);
        Eigen::Vector3d Xc;
        ok = vision::ray_plane(pl, nq.x, nq.y, Xc);
        if (ok) {
          height = fl.d_m - fl.n.dot(Xc);
          wp = vision::cam_to_world(s.meas[static_cast<std::size_t>(i)], s.cam, Xc);
        }
      }
    }
    ft.stop(acc.ms, acc.cpu);
    benchmark::DoNotOptimize(wp);
    acc.total++;
    if (ok) {
      acc.valid++;
      acc.add_truth(s, i, wp, aim_px, height);
    }
    i = i + 1 < n ? i + 1 : back;
  }
  acc.report(state);
  const double b50 = vision::synth::percentile(acc.ms, 0.50), bc50 = vision::synth::percentile(acc.cpu, 0.50);
  if (g_pipeline_p50_ms > 0 && b50 > 0) {
    state.counters["pipeline_over_baseline_p50"] = g_pipeline_p50_ms / b50;
    if (bc50 > 0) state.counters["pipeline_over_baseline_cpu_p50"] = g_pipeline_cpu_p50_ms / bc50;
    g_ratio_line[0] = g_pipeline_p50_ms; g_ratio_line[1] = b50;
    g_ratio_line[2] = g_pipeline_cpu_p50_ms; g_ratio_line[3] = bc50;
    // Google Benchmark calls this function several times while sizing the run; the last
    // call's figures are the reported ones, printed once at exit.
    static bool registered = false;
    if (!registered) registered = std::atexit(print_ratio) == 0;
  }
}

}  // namespace

BENCHMARK(VISION_LandingPipeline_640x480)->Unit(benchmark::kMillisecond);
BENCHMARK(VISION_BaselineOpenCV_640x480)->Unit(benchmark::kMillisecond);

// At least 1.5 s per benchmark: a few hundred frames for the p50/p99 counters.
int main(int argc, char** argv) { return fsw::bench::run_main(argc, argv, "1.5"); }
