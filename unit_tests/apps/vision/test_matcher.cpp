// Matcher: the gated (tracking) scan must give exactly the matches of a brute-force scan with
// the same gate, whatever the grid layout does to the order candidates are visited in. The
// reference below is written from the rules in matcher.hpp (sign, scale jump, radius,
// max_hamming, ratio with ties counting as second best, lowest index on ties, mutual check),
// not from the implementation.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <CppUTest/TestHarness.h>

#include "matcher.hpp"

namespace {

// Small deterministic generator (the test must not depend on the library's random engine).
struct Lcg {
  std::uint64_t s;
  std::uint64_t next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return s;
  }
  float uniform(float lo, float hi) { return lo + (hi - lo) * static_cast<float>((next() >> 40) & 0xFFFFFF) / 16777216.0f; }
};

int hamming_ref(const vision::Feature& a, const vision::Feature& b) {
  int d = 0;
  for (int w = 0; w < vision::kDescWords; ++w) {
    std::uint64_t x = a.desc[w] ^ b.desc[w];
    for (int bit = 0; bit < 64; ++bit) d += static_cast<int>((x >> bit) & 1u);
  }
  return d;
}

// Current-frame features: random positions; descriptors are noisy copies of a few hundred
// "true" ones so that good, ambiguous and tied matches all occur.
void make_sets(std::uint64_t seed, int na, int nb, std::vector<vision::Feature>& a, std::vector<vision::Feature>& b) {
  Lcg g{seed};
  a.assign(static_cast<std::size_t>(na), vision::Feature{});
  b.assign(static_cast<std::size_t>(nb), vision::Feature{});
  for (int j = 0; j < nb; ++j) {
    vision::Feature& f = b[static_cast<std::size_t>(j)];
    f.x = g.uniform(24.f, 616.f);
    f.y = g.uniform(24.f, 456.f);
    f.sign = (g.next() >> 33) & 1u ? 1 : -1;
    f.level = static_cast<std::uint8_t>((g.next() >> 35) % 4);
    for (int w = 0; w < vision::kDescWords; ++w) f.desc[w] = g.next();
    if (j % 7 == 3 && j > 0) {
      // Exact duplicate descriptor of a neighbour: forces distance ties.
      for (int w = 0; w < vision::kDescWords; ++w) f.desc[w] = b[static_cast<std::size_t>(j - 1)].desc[w];
    }
  }
  for (int i = 0; i < na; ++i) {
    vision::Feature& f = a[static_cast<std::size_t>(i)];
    const vision::Feature& src = b[static_cast<std::size_t>((i * 5) % nb)];
    f = src;
    f.x = src.x + g.uniform(-60.f, 60.f);  // moved by up to 60 px
    f.y = src.y + g.uniform(-60.f, 60.f);
    // Some predicted far off the image on either side (pose prediction in a manoeuvre).
    if (i % 13 == 1) f.x = (i % 2) ? -900.f : 2500.f;
    if (i % 17 == 2) f.y = (i % 2) ? -700.f : 1900.f;
    if (i % 11 == 5) f.level = static_cast<std::uint8_t>(std::min(3, src.level + 2));  // scale jump too large
    const int flips = static_cast<int>((g.next() >> 40) % 50);  // 0..49 bits of noise
    for (int k = 0; k < flips; ++k) {
      const int bit = static_cast<int>((g.next() >> 40) % 256);
      f.desc[bit / 64] ^= 1ULL << (bit % 64);
    }
  }
}

std::vector<vision::Match> brute_force(const std::vector<vision::Feature>& a, const std::vector<vision::Feature>& b,
                                       const vision::MatcherParams& p, float radius_px) {
  const int na = static_cast<int>(a.size()), nb = static_cast<int>(b.size());
  const int big = 1 << 20;
  std::vector<int> b1(na, big), b2(na, big), bi(na, -1), bb(nb, big), bbi(nb, -1);
  for (int i = 0; i < na; ++i) {
    for (int j = 0; j < nb; ++j) {
      const vision::Feature& fa = a[static_cast<std::size_t>(i)];
      const vision::Feature& fb = b[static_cast<std::size_t>(j)];
      const float dx = fa.x - fb.x, dy = fa.y - fb.y;
      if (dx * dx + dy * dy > radius_px * radius_px) continue;
      if (fa.sign != fb.sign || std::abs(fa.level - fb.level) > p.max_scale_diff) continue;
      const int d = hamming_ref(fa, fb);
      if (d < b1[i]) {
        b2[i] = b1[i];
        b1[i] = d;
        bi[i] = j;
      } else if (d == b1[i]) {
        b2[i] = d;
        bi[i] = std::min(bi[i], j);
      } else if (d < b2[i]) {
        b2[i] = d;
      }
      if (d < bb[j]) {
        bb[j] = d;
        bbi[j] = i;
      }
    }
  }
  std::vector<vision::Match> out;
  for (int i = 0; i < na; ++i) {
    const int j = bi[i];
    if (j < 0 || b1[i] > p.max_hamming) continue;
    if (b2[i] < big && static_cast<float>(b1[i]) > p.ratio * static_cast<float>(b2[i])) continue;
    if (p.mutual && bbi[j] != i) continue;
    out.push_back(vision::Match{i, j, b1[i]});
  }
  return out;
}

void check_same(const std::vector<vision::Match>& want, const vision::Match* got, int n) {
  CHECK_EQUAL(static_cast<int>(want.size()), n);
  for (int k = 0; k < n; ++k) {
    CHECK_EQUAL(want[static_cast<std::size_t>(k)].a, got[k].a);
    CHECK_EQUAL(want[static_cast<std::size_t>(k)].b, got[k].b);
    CHECK_EQUAL(want[static_cast<std::size_t>(k)].dist, got[k].dist);
  }
}

}  // namespace

TEST_GROUP(VisionMatcher){};

// The flight table's 144 px gate and the 48 px code default, on 600-feature sets (the table's
// max_features) with ties and scale jumps: identical matches to the brute-force scan.
TEST(VisionMatcher, GatedScanEqualsBruteForceWithTheSameGate) {
  vision::MatcherParams p;
  p.max_hamming = 60;
  p.ratio = 0.8f;
  p.mutual = true;
  p.max_scale_diff = 1;
  vision::Matcher m;
  CHECK_TRUE(m.init(600, p));
  std::vector<vision::Match> out(600);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    std::vector<vision::Feature> a, b;
    make_sets(seed, 600, 600, a, b);
    for (const float radius : {144.0f, 48.0f}) {
      const std::vector<vision::Match> want = brute_force(a, b, p, radius);
      CHECK_TRUE(want.size() > 50);  // the sets do produce matches to compare
      const int n = m.match(a.data(), 600, b.data(), 600, radius, out.data(), 600);
      check_same(want, out.data(), n);
    }
  }
}

// Without mutual check and with a tight ratio the bookkeeping of second-best distances and of
// each current feature's best reference decides more of the result: still identical.
TEST(VisionMatcher, GatedScanEqualsBruteForceWithoutMutualCheck) {
  vision::MatcherParams p;
  p.max_hamming = 80;
  p.ratio = 0.7f;
  p.mutual = false;
  p.max_scale_diff = 0;
  vision::Matcher m;
  CHECK_TRUE(m.init(600, p));
  std::vector<vision::Match> out(600);
  std::vector<vision::Feature> a, b;
  make_sets(9, 500, 600, a, b);
  const std::vector<vision::Match> want = brute_force(a, b, p, 144.0f);
  CHECK_TRUE(want.size() > 50);
  const int n = m.match(a.data(), 500, b.data(), 600, 144.0f, out.data(), 600);
  check_same(want, out.data(), n);
}

namespace {

// Best and second-best bookkeeping of the rules (ties count as second, lowest index on ties).
struct RefBest {
  int b1 = 1 << 20, b2 = 1 << 20, bi = -1;
  void note(int d, int j) {
    if (d < b1) {
      b2 = b1;
      b1 = d;
      bi = j;
    } else if (d == b1) {
      b2 = d;
      bi = std::min(bi, j);
    } else if (d < b2) {
      b2 = d;
    }
  }
  bool passes(const vision::MatcherParams& p) const {
    if (bi < 0 || b1 > p.max_hamming) return false;
    return !(b2 < (1 << 20) && static_cast<float>(b1) > p.ratio * static_cast<float>(b2));
  }
};

// Pose windows, written from matcher.hpp's rules: inside the window first (ratio and mutual
// among the window's candidates), else the gate's match if it lies on the band about the
// epipolar line; a gate match never takes a feature of b a window match took.
std::vector<vision::Match> brute_force_windows(const std::vector<vision::Feature>& a,
                                               const std::vector<vision::Feature>& b,
                                               const std::vector<vision::PoseWindow>& w,
                                               const vision::MatcherParams& p, float radius_px) {
  const int na = static_cast<int>(a.size()), nb = static_cast<int>(b.size());
  const int big = 1 << 20;
  std::vector<RefBest> in_window(static_cast<std::size_t>(na)), in_gate(static_cast<std::size_t>(na));
  std::vector<int> wb(nb, big), wbi(nb, -1), gb(nb, big), gbi(nb, -1);
  for (int i = 0; i < na; ++i) {
    const vision::Feature& fa = a[static_cast<std::size_t>(i)];
    const vision::PoseWindow& wi = w[static_cast<std::size_t>(i)];
    for (int j = 0; j < nb; ++j) {
      const vision::Feature& fb = b[static_cast<std::size_t>(j)];
      const float dx = fa.x - fb.x, dy = fa.y - fb.y;
      if (dx * dx + dy * dy > radius_px * radius_px) continue;
      if (fa.sign != fb.sign || std::abs(fa.level - fb.level) > p.max_scale_diff) continue;
      const int d = hamming_ref(fa, fb);
      const float ex = fb.x - wi.x, ey = fb.y - wi.y;
      const bool has_window = wi.radius_px > 0.f;
      if (has_window && ex * ex + ey * ey <= wi.radius_px * wi.radius_px) {
        in_window[static_cast<std::size_t>(i)].note(d, j);
        if (d < wb[j]) { wb[j] = d; wbi[j] = i; }
      }
      in_gate[static_cast<std::size_t>(i)].note(d, j);
      if (d < gb[j]) { gb[j] = d; gbi[j] = i; }
    }
  }
  std::vector<int> taken(nb, 0), by_window(na, 0);
  for (int i = 0; i < na; ++i) {
    const RefBest& r = in_window[static_cast<std::size_t>(i)];
    if (!r.passes(p) || (p.mutual && wbi[r.bi] != i)) continue;
    by_window[i] = 1;
    taken[r.bi] = 1;
  }
  std::vector<vision::Match> out;
  for (int i = 0; i < na; ++i) {
    if (by_window[i]) {
      out.push_back(vision::Match{i, in_window[static_cast<std::size_t>(i)].bi, in_window[static_cast<std::size_t>(i)].b1});
      continue;
    }
    const RefBest& r = in_gate[static_cast<std::size_t>(i)];
    if (!r.passes(p) || (p.mutual && gbi[r.bi] != i) || taken[r.bi]) continue;
    const vision::PoseWindow& wi = w[static_cast<std::size_t>(i)];
    const vision::Feature& fb = b[static_cast<std::size_t>(r.bi)];
    const bool band = wi.radius_px > 0.f && (wi.band_dx != 0.f || wi.band_dy != 0.f);
    if (band && std::fabs((fb.x - wi.x) * wi.band_dy - (fb.y - wi.y) * wi.band_dx) > wi.radius_px) continue;
    out.push_back(vision::Match{i, r.bi, r.b1});
  }
  return out;
}

// Windows for the sets of make_sets: half of the features get one, centred near the true
// position of their source feature or off it (a wrong depth), with and without a band.
std::vector<vision::PoseWindow> make_windows(std::uint64_t seed, const std::vector<vision::Feature>& a,
                                             const std::vector<vision::Feature>& b) {
  Lcg g{seed * 977};
  std::vector<vision::PoseWindow> w(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (i % 2 == 1) continue;  // no window
    const vision::Feature& src = b[(i * 5) % b.size()];
    vision::PoseWindow& pw = w[i];
    const bool off = i % 6 == 4;
    pw.x = src.x + g.uniform(-3.f, 3.f) + (off ? 30.f : 0.f);
    pw.y = src.y + g.uniform(-3.f, 3.f);
    pw.radius_px = g.uniform(2.f, 12.f);
    if (i % 4 == 0) {
      const float ang = g.uniform(0.f, 6.2831853f);
      pw.band_dx = std::cos(ang);
      pw.band_dy = std::sin(ang);
    }
  }
  return w;
}

}  // namespace

// The pose windows of tracking on the same 600-feature sets (some windows on the feature,
// some off it, some with a band): identical matches to the scan written from the rules, and
// windows that change the result (they do something to compare).
TEST(VisionMatcher, PoseWindowsEqualBruteForceFromTheRules) {
  for (const bool mutual : {true, false}) {
    vision::MatcherParams p;
    p.max_hamming = 60;
    p.ratio = 0.8f;
    p.mutual = mutual;
    p.max_scale_diff = 1;
    vision::Matcher m;
    CHECK_TRUE(m.init(600, p));
    std::vector<vision::Match> out(600);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      std::vector<vision::Feature> a, b;
      make_sets(seed, 600, 600, a, b);
      const std::vector<vision::PoseWindow> w = make_windows(seed, a, b);
      const std::vector<vision::Match> want = brute_force_windows(a, b, w, p, 144.0f);
      const int n = m.match(a.data(), 600, b.data(), 600, 144.0f, w.data(), out.data(), 600);
      check_same(want, out.data(), n);
      CHECK_TRUE(m.window_matches_last() > 20);
      const std::vector<vision::Match> plain = brute_force(a, b, p, 144.0f);
      bool differs = plain.size() != want.size();
      for (std::size_t k = 0; !differs && k < want.size(); ++k) differs = plain[k].b != want[k].b || plain[k].a != want[k].a;
      CHECK_TRUE(differs);
    }
  }
}

// A feature whose gate holds two equally good twins (the ratio test fails on the gate) is matched
// to the twin inside its window; without a window it is not matched at all.
TEST(VisionMatcher, TheWindowPicksTheTwinTheGateCannot) {
  vision::MatcherParams p;
  vision::Matcher m;
  CHECK_TRUE(m.init(8, p));
  vision::Feature f;
  f.x = 100.f;
  f.y = 100.f;
  for (int w = 0; w < vision::kDescWords; ++w) f.desc[w] = 0x5555AAAA3333CCCCULL * static_cast<std::uint64_t>(w + 1);
  vision::Feature twin1 = f, twin2 = f;  // each 5 bits from f (image noise): equally good
  for (int bit = 0; bit < 5; ++bit) {
    twin1.desc[0] ^= 1ULL << bit;
    twin2.desc[1] ^= 1ULL << (bit + 7);
  }
  twin1.x = 90.f;   // 10 px left of the gate centre
  twin2.x = 140.f;  // 40 px right: the true one, where the pose puts it
  const vision::Feature cur[2] = {twin1, twin2};
  vision::Match out[2];
  CHECK_EQUAL(0, m.match(&f, 1, cur, 2, 144.f, out, 2));
  vision::PoseWindow win;
  win.x = 141.f;
  win.y = 101.f;
  win.radius_px = 4.f;
  CHECK_EQUAL(1, m.match(&f, 1, cur, 2, 144.f, &win, out, 2));
  CHECK_EQUAL(1, out[0].b);
  // A window that holds neither (a wrong depth): the gate decides, and its ratio test fails.
  win.x = 120.f;
  win.band_dx = 1.f;
  CHECK_EQUAL(0, m.match(&f, 1, cur, 2, 144.f, &win, out, 2));
  // One twin only (the gate's match is unique): it stands on the band along x, not along y.
  CHECK_EQUAL(1, m.match(&f, 1, cur + 1, 1, 144.f, &win, out, 2));
  win.band_dx = 0.f;
  win.band_dy = 1.f;
  CHECK_EQUAL(0, m.match(&f, 1, cur + 1, 1, 144.f, &win, out, 2));
}
