// The pre-flight probes: measure on the running system what preflight.cpp's checks judge.
#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fsw/table.hpp"
#include "preflight.hpp"

namespace plat {
namespace {
// The soft limit of one resource: false if unreadable; unlimited for RLIM_INFINITY (value 0).
bool read_soft_limit(int resource, bool& unlimited, std::uint64_t& value) {
  rlimit rl{};
  if (getrlimit(static_cast<__rlimit_resource_t>(resource), &rl) != 0) return false;
  unlimited = rl.rlim_cur == RLIM_INFINITY;
  value = unlimited ? 0 : static_cast<std::uint64_t>(rl.rlim_cur);
  return true;
}
}  // namespace

RtFacts probe_rt_priority(int priority) {
  RtFacts f;
  f.limit_known = read_soft_limit(RLIMIT_RTPRIO, f.unlimited, f.rtprio_limit);
  // Ask for the real thing on this thread, then give it back.
  int old_policy = 0;
  sched_param old_param{};
  if (pthread_getschedparam(pthread_self(), &old_policy, &old_param) != 0) {
    f.fifo_errno = EINVAL;
    return f;
  }
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  f.fifo_probe_ok = rc == 0;
  f.fifo_errno = rc;
  if (rc == 0 && pthread_setschedparam(pthread_self(), old_policy, &old_param) != 0) {
    std::fprintf(stderr, "preflight: could not restore this thread's scheduling policy\n");
  }
  return f;
}

MemlockFacts probe_memlock() {
  MemlockFacts f;
  f.limit_known = read_soft_limit(RLIMIT_MEMLOCK, f.unlimited, f.limit_bytes);
  if (mlockall(MCL_CURRENT) == 0) {
    f.lock_probe_ok = true;
    munlockall();
  } else {
    f.lock_errno = errno;
  }
  return f;
}

namespace {
bool read_word(const char* path, char* out, std::size_t cap) {
  std::FILE* fp = std::fopen(path, "r");
  if (fp == nullptr) return false;
  const bool ok = std::fgets(out, static_cast<int>(cap), fp) != nullptr;
  std::fclose(fp);
  if (!ok) return false;
  out[std::strcspn(out, " \t\r\n")] = '\0';
  return true;
}

bool is_dir(const char* path) {
  struct stat st {};
  return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}
}  // namespace

GovernorFacts probe_cpu_governor(const char* cpu_dir) {
  GovernorFacts f;
  constexpr int kMaxCpus = 256;
  char path[512];
  for (int cpu = 0; cpu < kMaxCpus; ++cpu) {
    std::snprintf(path, sizeof(path), "%s/cpu%d", cpu_dir, cpu);
    if (!is_dir(path)) break;
    ++f.cpus;
    char gov[32];
    std::snprintf(path, sizeof(path), "%s/cpu%d/cpufreq/scaling_governor", cpu_dir, cpu);
    if (!read_word(path, gov, sizeof(gov))) continue;
    ++f.cpus_with_cpufreq;
    if (std::strcmp(gov, "performance") != 0) {
      if (f.cpus_not_performance == 0) {
        f.first_bad_cpu = cpu;
        std::snprintf(f.first_bad_governor, sizeof(f.first_bad_governor), "%s", gov);
      }
      ++f.cpus_not_performance;
    }
  }
  return f;
}

namespace {
// CRC-32 of a whole file, read in fixed chunks. False if it cannot be read.
bool file_crc32(const char* path, std::uint32_t& crc) {
  std::FILE* fp = std::fopen(path, "rb");
  if (fp == nullptr) return false;
  unsigned char buf[4096];
  crc = 0;
  bool ok = true;
  for (;;) {  // bounded by the file size: each pass consumes up to 4 KiB or ends
    const std::size_t n = std::fread(buf, 1, sizeof(buf), fp);
    if (n > 0) crc = fsw::crc32(buf, n, crc);
    if (n < sizeof(buf)) {
      ok = std::ferror(fp) == 0;
      break;
    }
  }
  std::fclose(fp);
  return ok;
}

void note_bad(TableCrcFacts& f, const char* what) {
  if (f.first_bad[0] == '\0') std::snprintf(f.first_bad, sizeof(f.first_bad), "%s", what);
}
}  // namespace

TableCrcFacts probe_table_crcs(const char* tables_dir, const char* manifest_path) {
  TableCrcFacts f;
  std::FILE* m = std::fopen(manifest_path, "r");
  if (m == nullptr) return f;
  f.manifest_found = true;
  constexpr std::uint32_t kMaxEntries = 128;
  char line[512];
  while (std::fgets(line, sizeof(line), m) != nullptr) {
    if (line[0] == '#' || line[0] == '\n') continue;
    char hex[16];
    char rel[400];
    if (std::sscanf(line, "%15s %399s", hex, rel) != 2 || std::strlen(hex) != 8 || f.files >= kMaxEntries) {
      f.manifest_malformed = true;
      line[std::strcspn(line, "\r\n")] = '\0';
      note_bad(f, line);
      break;
    }
    char* end = nullptr;
    const unsigned long want = std::strtoul(hex, &end, 16);
    if (end == nullptr || *end != '\0') {
      f.manifest_malformed = true;
      note_bad(f, hex);
      break;
    }
    ++f.files;
    char path[1024];
    std::snprintf(path, sizeof(path), "%s/%s", tables_dir, rel);
    std::uint32_t got = 0;
    if (!file_crc32(path, got)) {
      ++f.missing;
      note_bad(f, rel);
    } else if (got != static_cast<std::uint32_t>(want)) {
      ++f.mismatches;
      note_bad(f, rel);
    }
  }
  std::fclose(m);
  return f;
}

DiskFacts probe_log_disk(const char* path, std::uint64_t needed_bytes) {
  DiskFacts f;
  f.needed_bytes = needed_bytes;
  std::snprintf(f.path, sizeof(f.path), "%s", path);
  char dir[512];
  std::snprintf(dir, sizeof(dir), "%s", path);
  for (int up = 0; up < 64; ++up) {  // bounded walk towards "/" (or ".") until a directory exists
    if (is_dir(dir)) break;
    char* slash = std::strrchr(dir, '/');
    if (slash == nullptr) {
      std::snprintf(dir, sizeof(dir), ".");
      break;
    }
    if (slash == dir) {
      dir[1] = '\0';
      break;
    }
    *slash = '\0';
  }
  struct statvfs sv {};
  if (statvfs(dir, &sv) != 0) {
    f.err = errno;
    return f;
  }
  f.known = true;
  f.free_bytes = static_cast<std::uint64_t>(sv.f_bavail) * sv.f_frsize;
  return f;
}

}  // namespace plat
