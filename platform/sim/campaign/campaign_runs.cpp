#include <dirent.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "campaign_runs.hpp"

namespace campaign {

namespace {

// One "m KEY ..." line back into its figure; false if the key or the value is not readable.
bool read_measured(std::istringstream& s, sil::SilReport& r) {
  std::string key, value;
  s >> key >> value;
  for (std::size_t i = 0; i < sil::measured_field_count(); ++i) {
    const sil::MeasuredField& m = sil::measured_field(i);
    if (key != m.key) continue;
    sil::Measured& v = r.*m.member;
    if (value == "null") {
      std::string reason;
      std::getline(s >> std::ws, reason);
      v = sil::Measured::none(reason.empty() ? "not measured" : reason.c_str());
      return true;
    }
    char* end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0') return false;
    v = sil::Measured::of(x);
    return true;
  }
  return false;
}

}  // namespace

bool run_in_children(std::size_t n, int jobs, const std::function<int(std::size_t)>& child,
                     const std::function<void(std::size_t, bool)>& done) {
  std::vector<pid_t> pids(n, -1);
  std::size_t next = 0, finished = 0, running = 0;
  bool forked_all = true;
  while (finished < next || (forked_all && next < n)) {
    while (forked_all && running < static_cast<std::size_t>(jobs) && next < n) {
      std::fflush(nullptr);  // a child must not inherit (and print again) the parent's buffers
      const pid_t pid = fork();
      if (pid == 0) {
        const int rc = child(next);
        std::fflush(nullptr);
        _exit(rc);
      }
      if (pid < 0) {
        std::perror("campaign: fork");
        forked_all = false;
        break;
      }
      pids[next++] = pid;
      ++running;
    }
    if (running == 0) break;
    int status = 0;
    const pid_t pid = wait(&status);
    if (pid < 0) break;
    --running;
    for (std::size_t i = 0; i < next; ++i) {
      if (pids[i] != pid) continue;
      ++finished;
      done(i, WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
  }
  return forked_all;
}

// A field of a flat summary.json ("key": "value" or "key": number), empty if absent.
std::string summary_field(const std::string& dir, const char* key) {
  std::ifstream f(dir + "/summary.json");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string t = ss.str(), k = std::string("\"") + key + "\": ";
  const std::size_t at = t.find(k);
  if (at == std::string::npos) return "";
  std::size_t b = at + k.size(), e = b;
  if (b < t.size() && t[b] == '"') e = t.find('"', ++b);
  else e = t.find_first_of(",\n}", b);
  return e == std::string::npos ? "" : t.substr(b, e - b);
}

void write_dump(const sil::SilReport& r, const std::string& path) {
  std::ofstream f(path);
  f.precision(9);
  f << "outcome " << r.outcome << "\nmission " << r.mission << "\nautonomy " << r.autonomy_outcome << "\n";
  f << "flags " << r.touchdown_detected << ' ' << r.false_touchdown << ' ' << r.estimate_valid << ' ' << r.passed_through
    << ' ' << r.collided << ' ' << r.wall_crossed << ' ' << r.have_target << "\n";
  f << "num " << r.waypoints << ' ' << r.sim_time_s << ' ' << r.wall_time_s << ' ' << r.target_center_m[0] << ' '
    << r.target_center_m[1] << ' ' << r.target_center_m[2] << "\n";
  for (std::size_t i = 0; i < sil::measured_field_count(); ++i) {
    const sil::MeasuredField& m = sil::measured_field(i);
    const sil::Measured& v = r.*m.member;
    f << "m " << m.key << ' ';
    if (v.ok()) f << v.value << "\n";
    else f << "null " << v.reason << "\n";
  }
  f << "sha " << r.telemetry_sha256 << "\n";
  // A drawn value: "D KEY VALUE [TEXT]" (TEXT: the rest of the line, no newlines in it).
  for (const sil::DrawnValue& d : r.drawn) f << "D " << d.key << ' ' << d.value << (d.text.empty() ? "" : " " + d.text) << "\n";
  for (const auto& p : r.trajectory) f << "T " << p.t_s << ' ' << p.truth_m[0] << ' ' << p.truth_m[1] << ' ' << p.truth_m[2] << "\n";
  for (const auto& w : r.raw_waypoints)
    f << "W " << w.t_s << ' ' << w.p_m[0] << ' ' << w.p_m[1] << ' ' << w.p_m[2] << ' ' << w.width_m << ' '
      << w.frame_t_s << ' ' << w.ref_t_s << ' ' << w.baseline_m << "\n";
  for (const auto& e : r.estimates)
    f << "E " << e.t_s << ' ' << e.mean_m[0] << ' ' << e.mean_m[1] << ' ' << e.mean_m[2] << ' ' << e.n << ' ' << e.width_m << "\n";
}

bool read_dump(const std::string& path, sil::SilReport& r) {
  std::ifstream f(path);
  if (!f) return false;
  std::string line;
  bool ok = true;
  while (std::getline(f, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "outcome") s >> r.outcome;
    else if (tag == "mission") s >> r.mission;
    else if (tag == "autonomy") s >> r.autonomy_outcome;
    else if (tag == "sha") s >> r.telemetry_sha256;
    else if (tag == "flags") {
      s >> r.touchdown_detected >> r.false_touchdown >> r.estimate_valid >> r.passed_through >> r.collided >> r.wall_crossed >>
          r.have_target;
      ok = ok && !s.fail();
    } else if (tag == "num") {
      s >> r.waypoints >> r.sim_time_s >> r.wall_time_s >> r.target_center_m[0] >> r.target_center_m[1] >> r.target_center_m[2];
      ok = ok && !s.fail();
    } else if (tag == "m") {
      ok = read_measured(s, r) && ok;
    } else if (tag == "D") {
      sil::DrawnValue d;
      s >> d.key >> d.value;
      ok = ok && !s.fail();
      std::getline(s >> std::ws, d.text);
      r.drawn.push_back(d);
    } else if (tag == "T") {
      sil::TracePoint p;
      s >> p.t_s >> p.truth_m[0] >> p.truth_m[1] >> p.truth_m[2];
      r.trajectory.push_back(p);
    } else if (tag == "W") {
      sil::WaypointMark w;
      s >> w.t_s >> w.p_m[0] >> w.p_m[1] >> w.p_m[2] >> w.width_m >> w.frame_t_s >> w.ref_t_s >> w.baseline_m;
      r.raw_waypoints.push_back(w);
    } else if (tag == "E") {
      sil::EstimateMark e;
      s >> e.t_s >> e.mean_m[0] >> e.mean_m[1] >> e.mean_m[2] >> e.n >> e.width_m;
      r.estimates.push_back(e);
    }
  }
  if (!ok) std::fprintf(stderr, "campaign: %s: unreadable line(s)\n", path.c_str());
  return ok && !r.outcome.empty();
}


// "I/N" (1 <= I <= N): this shard flies the run indexes i with i % N == I - 1.
bool parse_shard(const std::string& text, int& index, int& count) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return false;
  char* end = nullptr;
  const long i = std::strtol(text.c_str(), &end, 10);
  if (end != text.c_str() + slash) return false;
  const long n = std::strtol(text.c_str() + slash + 1, &end, 10);
  if (*end != '\0' || n < 1 || n > 100000 || i < 1 || i > n) return false;
  index = static_cast<int>(i);
  count = static_cast<int>(n);
  return true;
}

// `campaign merge --out DIR SHARD_DIR...`: the summary the whole campaign would have given,
// from the runs/NAME.txt reports of its shards (same variant and seed; each run once).
int merge_shards(int argc, char** argv) {
  CLI::App cli{"Merge campaign shards (campaign --shard I/N) into one summary"};
  std::string out = "build/campaign";
  std::vector<std::string> dirs;
  cli.add_option("--out", out, "output directory of the merged summary")->capture_default_str();
  cli.add_option("dirs", dirs, "the shards' output directories")->required();
  CLI11_PARSE(cli, argc, argv);
  const std::string variant = summary_field(dirs[0], "variant"), seed_text = summary_field(dirs[0], "seed");
  if (variant.empty() || seed_text.empty()) {
    std::fprintf(stderr, "campaign merge: %s/summary.json missing or unreadable\n", dirs[0].c_str());
    return 1;
  }
  std::vector<Result> res;
  for (const std::string& d : dirs) {
    if (summary_field(d, "variant") != variant || summary_field(d, "seed") != seed_text) {
      std::fprintf(stderr, "campaign merge: %s is a shard of another campaign (variant or seed differ)\n", d.c_str());
      return 1;
    }
    DIR* dp = opendir((d + "/runs").c_str());
    if (dp == nullptr) {
      std::fprintf(stderr, "campaign merge: no %s/runs\n", d.c_str());
      return 1;
    }
    for (dirent* e = readdir(dp); e != nullptr; e = readdir(dp)) {
      const std::string name = e->d_name;
      if (name.size() < 5 || name.compare(name.size() - 4, 4, ".txt") != 0) continue;
      Result r;
      r.spec.sc.name = name.substr(0, name.size() - 4);
      const std::size_t at = r.spec.sc.name.rfind("_run");
      if (at == std::string::npos) continue;
      r.spec.index = std::atoi(r.spec.sc.name.c_str() + at + 4);
      r.spec.kind = r.spec.sc.name.compare(0, 8, "landing_") == 0 ? r.spec.sc.name.substr(8, at - 8) : "ingress";
      r.ok = read_dump(d + "/runs/" + name, r.rep);
      r.rep.scenario = r.spec.sc.name;
      for (const Result& o : res) {
        if (o.spec.index == r.spec.index) {
          std::fprintf(stderr, "campaign merge: run %s is in two shards\n", r.spec.sc.name.c_str());
          closedir(dp);
          return 1;
        }
      }
      res.push_back(r);
    }
    closedir(dp);
  }
  std::sort(res.begin(), res.end(), [](const Result& a, const Result& b) { return a.spec.index < b.spec.index; });
  if (std::system(("mkdir -p '" + out + "'").c_str()) != 0) return 1;
  double wall_s = 0;
  for (const Result& r : res) wall_s += r.rep.wall_time_s;
  std::printf("campaign merge: %zu runs from %zu shards\n", res.size(), dirs.size());
  return summarize(res, out, variant, std::strtoull(seed_text.c_str(), nullptr, 10), wall_s);
}


}  // namespace campaign
