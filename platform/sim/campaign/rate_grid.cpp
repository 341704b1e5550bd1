#include "rate_grid.hpp"

#include "campaign_runs.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace campaign {

namespace {

std::string point_dir(const RateGridArgs& a, const RatePoint& p) {
  char b[64];
  std::snprintf(b, sizeof b, "/rate_%ghz_%lldms", p.rate_hz, static_cast<long long>(p.latency_us / 1000));
  return a.out + b;
}

// One campaign at the point, its console output in DIR/campaign.log. False if it could not
// be started or ended with a tool error (a point whose runs fail their targets is not that).
bool fly_point(const RateGridArgs& a, const RatePoint& p, const std::string& dir) {
  if (std::system(("mkdir -p '" + dir + "'").c_str()) != 0) return false;
  std::vector<std::string> args = {a.self_exe,
                                   "--variant", "nominal",
                                   "--runs", std::to_string(a.runs),
                                   "--ingress", std::to_string(a.ingress_runs),
                                   "--seed", std::to_string(a.seed),
                                   "--jobs", std::to_string(a.jobs),
                                   "--tables", a.tables,
                                   "--out", dir,
                                   "--vision-rate-hz", std::to_string(p.rate_hz),
                                   "--vision-latency-us", std::to_string(p.latency_us)};
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(&s[0]);
  argv.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return false;
  if (pid == 0) {
    const int fd = open((dir + "/campaign.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      (void)dup2(fd, STDOUT_FILENO);
      (void)dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return false;
  return WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 3;  // 3: some runs failed to fly
}

// A number of DIR/summary.json (campaign::summary_field); NAN when the file or key is missing
// or the value is null.
double summary_number(const std::string& dir, const char* key) {
  const std::string v = summary_field(dir, key);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  return end == v.c_str() ? NAN : x;
}

// False when the point's summary.json is missing or lacks its run counts.
bool read_point(const std::string& dir, RatePointResult& r) {
  auto count = [&](const char* key) {
    const double v = summary_number(dir, key);
    return std::isfinite(v) ? static_cast<int>(v) : -1;
  };
  r.landing_runs = count("landing_runs");
  r.on_target = count("landed_on_target");
  r.crashed = count("landing_crashed");
  r.off_target = count("landed_off_target");
  r.td_p95_m = summary_number(dir, "touchdown_lateral_err_p95_m");
  r.td_max_m = summary_number(dir, "touchdown_lateral_err_max_m");
  r.detection_p50_s = summary_number(dir, "detection_time_p50_s");
  r.ingress_runs = count("ingress_runs");
  r.fitting = count("ingress_fitting_openings");
  r.fitting_passed = count("ingress_fitting_passed");
  r.too_small = count("ingress_too_small");
  r.too_small_refused = count("ingress_too_small_refused");
  r.collided = count("ingress_collided");
  r.ran = r.landing_runs >= 0 && r.ingress_runs >= 0;
  return r.ran;
}

std::string fmt_mm(double v_m) {
  if (!std::isfinite(v_m)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f mm", v_m * 1000);
  return b;
}

std::string fmt_s(double v_s) {
  if (!std::isfinite(v_s)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f s", v_s);
  return b;
}

}  // namespace

bool RatePointResult::pass() const {
  if (!ran) return false;
  const bool landing_ok = landing_runs == 0 || (crashed == 0 && off_target == 0 &&
                                                30 * (landing_runs - on_target) <= landing_runs &&
                                                std::isfinite(td_p95_m) && td_p95_m <= 0.03);
  const bool ingress_ok = fitting_passed == fitting && too_small_refused == too_small && collided == 0;
  return landing_ok && ingress_ok;
}

int run_rate_grid(const RateGridArgs& a) {
  std::vector<RatePointResult> res;
  for (const RatePoint& p : kRateGrid) {
    const std::string dir = point_dir(a, p);
    std::printf("rategrid: %g Hz cap, %lld ms per frame (%s) -> %s\n", p.rate_hz,
                static_cast<long long>(p.latency_us / 1000), p.what, dir.c_str());
    std::fflush(stdout);
    RatePointResult r;
    if (!fly_point(a, p, dir) || !read_point(dir, r)) {
      std::fprintf(stderr, "rategrid: the campaign at %s did not complete (see its campaign.log)\n", dir.c_str());
      return 1;
    }
    res.push_back(r);
  }
  std::ostringstream md, csv;
  md << "| vision cap | time per frame | landed on target | crashed / off target | touchdown p95 | touchdown max"
        " | detection p50 | fitting passed | too small refused | collisions | point |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  csv << "rate_hz,latency_us,landing_runs,on_target,crashed,off_target,td_p95_m,td_max_m,detection_p50_s,"
         "ingress_runs,fitting,fitting_passed,too_small,too_small_refused,collided,pass\n";
  bool all = true;
  for (std::size_t i = 0; i < res.size(); ++i) {
    const RatePoint& p = kRateGrid[i];
    const RatePointResult& r = res[i];
    all = all && r.pass();
    md << "| " << p.rate_hz << " Hz | " << p.latency_us / 1000 << " ms | " << r.on_target << "/" << r.landing_runs
       << " | " << r.crashed << " / " << r.off_target << " | " << fmt_mm(r.td_p95_m) << " | " << fmt_mm(r.td_max_m)
       << " | " << fmt_s(r.detection_p50_s) << " | " << r.fitting_passed << "/" << r.fitting << " | "
       << r.too_small_refused << "/" << r.too_small << " | " << r.collided << " | " << (r.pass() ? "pass" : "FAIL")
       << " |\n";
    csv << p.rate_hz << ',' << p.latency_us << ',' << r.landing_runs << ',' << r.on_target << ',' << r.crashed << ','
        << r.off_target << ',' << r.td_p95_m << ',' << r.td_max_m << ',' << r.detection_p50_s << ',' << r.ingress_runs
        << ',' << r.fitting << ',' << r.fitting_passed << ',' << r.too_small << ',' << r.too_small_refused << ','
        << r.collided << ',' << (r.pass() ? 1 : 0) << '\n';
  }
  std::ofstream(a.out + "/rate_grid.md") << md.str();
  std::ofstream(a.out + "/rate_grid.csv") << csv.str();
  std::printf("\n%s\nrategrid: %s; table in %s/rate_grid.md and rate_grid.csv\n", md.str().c_str(),
              all ? "every point passes" : "some points FAIL", a.out.c_str());
  return all ? 0 : 3;
}

}  // namespace campaign
