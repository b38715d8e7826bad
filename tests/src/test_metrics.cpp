// Metrics: errors in ulps and bits, the Wilson interval, outcome classes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "src/judgement.hpp"
#include "campaign/json_out.hpp"
#include "campaign/runner.hpp"
#include "campaign/stats.hpp"
#include "src/families/quadratic.hpp"
#include "src/families/sphere.hpp"

namespace {

using namespace graze;

TEST(Metrics, EqualValuesHaveNoError) {
  EXPECT_EQ(error_of<double>(1.5, 1.5).bits, 0.0);
  EXPECT_EQ(error_of<float>(0.0f, -0.0f).ulps, 0.0);
}

TEST(Metrics, OneUlpIsOneBit) {
  EXPECT_EQ(error_of<double>(1.0, std::nextafter(1.0, 2.0)).bits, 1.0);
  EXPECT_EQ(error_of<long double>(1.0L, std::nextafter(1.0L, 2.0L)).ulps, 1.0);
  EXPECT_DOUBLE_EQ(error_of<double>(1.0, std::nextafter(std::nextafter(std::nextafter(1.0, 2.0), 2.0), 2.0)).bits, 2.0);
}

TEST(Metrics, NonFiniteAnswerIsTheFullWidth) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of<double>(nan, 1.0).bits, 64.0);
  EXPECT_EQ(error_of<float>(INFINITY, 1.0f).bits, 32.0);
  EXPECT_EQ(error_of<long double>(-INFINITY, 1.0L).bits, 80.0);
  // Infinity where the exact answer is infinite too is exact.
  EXPECT_EQ(error_of<double>(INFINITY, INFINITY).bits, 0.0);
}

TEST(Metrics, OppositeSignsAreFarApart) {
  // From −1 to 1: twice the number of doubles in (0, 1], about 2^63.
  EXPECT_NEAR(error_of<double>(-1.0, 1.0).bits, 63.0, 0.01);
}

TEST(Metrics, WilsonInterval) {
  // Known values: 0 of 10 → [0, 0.2775]; 5 of 10 → [0.2366, 0.7634].
  Interval a = wilson(0, 10);
  EXPECT_EQ(a.rate, 0.0);
  EXPECT_NEAR(a.lo, 0.0, 1e-12);
  EXPECT_NEAR(a.hi, 0.2775, 1e-4);
  Interval b = wilson(5, 10);
  EXPECT_NEAR(b.lo, 0.2366, 1e-4);
  EXPECT_NEAR(b.hi, 0.7634, 1e-4);
  EXPECT_EQ(wilson(0, 0).hi, 0.0);
}

const Routine& routine(const std::string& name) {
  for (const auto& r : routines())
    if (r.name == name) return r;
  throw std::runtime_error("no routine " + name);
}

// A sphere case for the judgement (its numbers are not read there).
Case sphere_case() { return Case::of(SphereCase{{{0, 0, -5}, {0, 0, 1}}, {0, 0, 0}, 1}); }

Outcome evaluate(const Routine& r, const Answer& a, const ExactAnswer& ex) {
  return r.family->judge(r, sphere_case(), a, ex, exact::Method::integer);
}

// Case i of a run of sphere/textbook/f64 added to its figures: the routine
// hit at t, the exact hit at 1 with the given grazing and cancellation.
void add_hit(RoutineStats& st, const Case& c, std::uint64_t i, long double t, double grazing,
             double cancellation = std::numeric_limits<double>::quiet_NaN()) {
  const Routine& r = routine("sphere/textbook/f64");
  Answer ans;
  ans.hit = true;
  ans.t = t;
  ExactAnswer ex;
  ex.verdict = "hit";
  ex.has_t = true;
  ex.t.f64 = ex.t.f80 = 1;
  ex.grazing = grazing;
  ex.cancellation_bits = cancellation;
  st.add(i, c, evaluate(r, ans, ex), ex, r);
}

ExactAnswer ray_exact(bool hit, double t, bool boundary = false) {
  ExactAnswer e;
  e.verdict = hit ? "hit" : "miss";
  e.has_t = hit;
  e.boundary = boundary;
  e.t.f64 = t;
  e.t.f32 = static_cast<float>(t);
  e.t.f80 = t;
  if (hit) {
    e.root_count = 2;
    e.roots[0] = e.t;
    e.roots[1].f64 = e.roots[1].f80 = 2 * t + 10;
    e.roots[1].f32 = static_cast<float>(2 * t + 10);
  }
  return e;
}

// Regression: 0 misclassified of n = 3 or n = 2000 gave lo = 0x1p-63
// (1.08e-19), a lower bound above the rate (546 of n < 3000 do; found by
// Runner.CountsAddUp on sphere/grazing).
TEST(Metrics, WilsonIntervalHoldsTheRateAtTheEnds) {
  for (std::uint64_t n : {1ull, 2ull, 3ull, 10ull, 1997ull, 2000ull, 100000ull, 1000003ull}) {
    EXPECT_EQ(wilson(0, n).lo, 0.0) << n;
    EXPECT_EQ(wilson(n, n).hi, 1.0) << n;
    for (std::uint64_t k : {std::uint64_t{0}, std::uint64_t{1}, n / 2, n}) {
      const Interval iv = wilson(k, n);
      EXPECT_LE(iv.lo, iv.rate) << k << "/" << n;
      EXPECT_GE(iv.hi, iv.rate) << k << "/" << n;
    }
  }
}

TEST(Metrics, FalseHitAndFalseMiss) {
  const Routine& r = routine("sphere/textbook/f64");
  Answer hit;
  hit.hit = true;
  hit.t = 1;
  Answer miss;
  EXPECT_TRUE(evaluate(r, hit, ray_exact(false, 0)).false_hit);
  EXPECT_TRUE(evaluate(r, miss, ray_exact(true, 1)).false_miss);
  auto ok = evaluate(r, hit, ray_exact(true, 1));
  EXPECT_FALSE(ok.misclassified());
  EXPECT_EQ(ok.err.bits, 0.0);
}

TEST(Metrics, BoundaryVerdictsAreNotMisclassified) {
  const Routine& r = routine("sphere/textbook/f64");
  Answer miss;
  auto o = evaluate(r, miss, ray_exact(true, 1, /*boundary=*/true));
  EXPECT_EQ(o.cls, Outcome::boundary);
  EXPECT_FALSE(o.misclassified());
}

TEST(Metrics, WrongRootIsTheOtherRoot) {
  const Routine& r = routine("sphere/textbook/f64");
  Answer far;
  far.hit = true;
  far.t = 12;  // exact roots 1 and 12
  auto o = evaluate(r, far, ray_exact(true, 1));
  EXPECT_TRUE(o.wrong_root);
}

TEST(Metrics, ExpressionInvalidWhereNotReal) {
  const Routine& r = routine("quadratic/herbie-quadp/f64");
  Answer a;
  a.value = 1;
  // x² + 1: b² − 4ac < 0, quadp is not a real number, Herbie leaves it out.
  const Case c = Case::of(QuadraticCase{{1, 0, 1}});
  EXPECT_EQ(r.family->judge(r, c, a, r.family->oracle(c, exact::kF64, exact::Method::integer), exact::Method::integer).cls,
            Outcome::invalid);
}

TEST(Metrics, StatsAreIndependentOfMergeOrder) {
  const Routine& r = routine("sphere/textbook/f64");
  Case c = sphere_case();
  RoutineStats a, b, ab, ba;
  for (int i = 0; i < 50; ++i) {
    Answer x;
    x.hit = true;
    x.t = 1.0 + i * 0x1p-52;
    auto o = evaluate(r, x, ray_exact(true, 1));
    (i % 2 ? a : b).add(i, c, o, ray_exact(true, 1), r);
  }
  RoutineStats a2 = a, b2 = b;
  ab.merge(std::move(a));
  ab.merge(std::move(b));
  ba.merge(std::move(b2));
  ba.merge(std::move(a2));
  EXPECT_EQ(ab.summary(r).dump(), ba.summary(r).dump());
}

}  // namespace

namespace {

TEST(Hist, SmallUlpCountsAreExact) {
  graze::Hist h;
  for (double u : {0.0, 1.0, 2.0, 3.0, 3.0}) h.add_ulps(u, std::log2(1 + u));
  EXPECT_EQ(h.quantile_ulps(0.5), 2.0);
  EXPECT_EQ(h.quantile_ulps(0.99), 3.0);
  EXPECT_EQ(h.max_ulps(), 3.0);
  EXPECT_NEAR(h.mean_bits(), (0 + 1 + std::log2(3.0) + 2 + 2) / 5, 1e-9);  // fixed point, 2^-32 a value
}

TEST(Hist, LargeValuesWithinABin) {
  graze::Hist h;
  const double u = 0x1.8p+40;
  h.add_ulps(u, std::log2(1 + u));
  EXPECT_NEAR(h.quantile_bits(0.5), std::log2(1 + u), 1.0 / 64);
  EXPECT_LE(h.quantile_bits(0.5), std::log2(1 + u));
}

// Merged histograms hold every value once: keys already present, new keys
// before, between and after them, small counts and large (binned) values,
// into a histogram already folded and into one not. Ranks stated by hand.
TEST(Hist, MergeHoldsEveryValueOfBoth) {
  auto add = [](graze::Hist& h, std::initializer_list<double> us) {
    for (double u : us) h.add_ulps(u, std::log2(1 + u));
  };
  graze::Hist a, b, c, d;
  add(a, {1, 100, 100, 0x1p20, 0x1p30});
  add(b, {1, 100, 0x1p20, 0x1p30});  // keys a has
  add(c, {5, 100, 200, 0x1p25, 0x1p40});  // one key a has, new keys between and after
  add(d, {0});                       // a new key before, not folded
  for (const graze::Hist* h : {&a, &b, &c}) (void)h->quantile_ulps(0.5);  // folded: keys in sorted bins
  a.merge(b);
  a.merge(c);
  a.merge(d);
  const double sorted[] = {0, 1, 1, 5, 100, 100, 100, 100, 200, 0x1p20, 0x1p20, 0x1p25, 0x1p30, 0x1p30, 0x1p40};
  const int n = 15;
  ASSERT_EQ(a.count(), static_cast<std::uint64_t>(n));
  for (int r = 1; r <= n; ++r) {
    const double q = a.quantile_ulps((r - 0.5) / n), want = sorted[r - 1];
    if (want < 65536) EXPECT_EQ(q, want) << "rank " << r;
    else EXPECT_NEAR(std::log2(1 + q), std::log2(1 + want), 1.0 / 64) << "rank " << r;
  }
  EXPECT_EQ(a.max_ulps(), 0x1p40);
  EXPECT_EQ(b.count(), 4u);  // the merged-in histogram is left as it was
  EXPECT_EQ(b.quantile_ulps(0.5), 100.0);
}

// Small counts are 32-bit: merges that would carry one past 2^32 − 1 fold
// first. Counts 2^33 of 1 ulp and 3·2^33 of 2 ulps, by 33 doublings.
TEST(Hist, SmallCountsBeyond32BitsStayExact) {
  graze::Hist h;
  h.add_ulps(1, 1);
  for (int i = 0; i < 3; ++i) h.add_ulps(2, std::log2(3.0));
  for (int i = 0; i < 33; ++i) {
    const graze::Hist copy = h;
    h.merge(copy);
  }
  ASSERT_EQ(h.count(), 0x1p35);
  EXPECT_EQ(h.quantile_ulps(0.25), 1.0);  // the 2^33-th value of 2^35
  EXPECT_EQ(h.quantile_ulps(0.2500001), 2.0);
  EXPECT_EQ(h.quantile_ulps(1.0), 2.0);
}

// The mean is a fixed-point sum of each value times 2^32 rounded half away
// from zero (as std::llround does): 2^-33 → 1, 2^-34 → 0, 1.5·2^-32 → 2,
// 1.25·2^-32 → 1, a sum of 4 over 4 values (ties to even: 3, truncation: 2).
TEST(Hist, MeanRoundsEachValueHalfAwayFromZero) {
  graze::Hist h(graze::Hist::bits);
  for (double b : {0x1p-33, 0x1p-34, 0x1.8p-32, 0x1.4p-32}) h.add_bits(b);
  EXPECT_EQ(h.mean_bits(), 0x1p-32);
}

// Keys that share a slot of the map's table of recent keys, looked up in
// turn, each find their own bucket; iteration stays in key order.
TEST(SortedMap, KeysSharingARecentSlotKeepTheirOwnValues) {
  graze::SortedMap<std::pair<int, int>, int> m;
  // (side, e) and (side, e + 32) fall in one slot of 32.
  const std::pair<int, int> keys[] = {{1, -3}, {1, 29}, {-1, 4}, {1, -35}, {0, 0}};
  for (int round = 0; round < 3; ++round)
    for (int i = 0; i < 5; ++i) m[keys[i]] += i + 1;
  std::vector<std::pair<std::pair<int, int>, int>> seen;
  for (const auto& [k, v] : m) seen.push_back({k, v});
  const std::vector<std::pair<std::pair<int, int>, int>> want = {
      {{-1, 4}, 9}, {{0, 0}, 15}, {{1, -35}, 12}, {{1, -3}, 3}, {{1, 29}, 6}};
  EXPECT_EQ(seen, want);
  graze::SortedMap<double, int> d;
  for (int round = 0; round < 2; ++round)
    for (double x : {0.5, -0.0, 0.0, 1e300, 0.25}) d[x] += 1;
  std::vector<std::pair<double, int>> dseen;
  for (const auto& [k, v] : d) dseen.push_back({k, v});
  // -0 and +0 are one key (neither is less than the other).
  const std::vector<std::pair<double, int>> dwant = {{-0.0, 4}, {0.25, 2}, {0.5, 2}, {1e300, 2}};
  EXPECT_EQ(dseen, dwant);
}

TEST(RoutineStatsState, RoundTripsAndMergesInAnyOrder) {
  using namespace graze;
  const Routine* r = &routine("sphere/textbook/f64");
  Case c = sphere_case();
  c.sweep_name = "k";
  RoutineStats a, b;
  for (int i = 0; i < 40; ++i) {
    c.sweep = i % 3;
    add_hit(i % 2 ? a : b, c, i, 1.0 + i * 0x1p-40, std::ldexp(1.0, -(i % 7)));
  }
  RoutineStats a2 = RoutineStats::from_state(a.state()), b2 = RoutineStats::from_state(b.state());
  EXPECT_EQ(a2.summary(*r).dump(), a.summary(*r).dump());
  RoutineStats ab, ba;
  ab.merge(std::move(a2));
  ab.merge(RoutineStats::from_state(b.state()));
  ba.merge(std::move(b2));
  ba.merge(RoutineStats::from_state(a.state()));
  EXPECT_EQ(ab.summary(*r).dump(), ba.summary(*r).dump());
}

// The store's states are written as text by JsonOut: every number must
// parse back to the same value, and any string (names read from a store or
// a plugin) must stay valid JSON.
TEST(JsonOut, NumbersParseBackToTheSameValues) {
  using namespace graze;
  const double ds[] = {0.1, -0.0, 0x1p-1074, 0x1.fffffffffffffp+1023, 0x1.0000000000001p0, -0x1.8p-1022, 1e23};
  const std::int64_t is[] = {std::numeric_limits<std::int64_t>::min(), -1, 0, std::numeric_limits<std::int64_t>::max()};
  JsonOut out;
  out.begin_object().key("d").begin_array();
  for (double d : ds) out.value(d);
  out.end_array().key("i").begin_array();
  for (std::int64_t i : is) out.value(i);
  out.end_array().field("u", std::numeric_limits<std::uint64_t>::max()).field("inf", HUGE_VAL).field("nan", std::nan(""));
  out.end_object();
  const auto j = nlohmann::json::parse(out.str());
  for (std::size_t k = 0; k < std::size(ds); ++k) {
    const double back = j["d"][k].get<double>();
    EXPECT_EQ(std::memcmp(&back, &ds[k], sizeof back), 0) << k << ": " << out.str();
  }
  for (std::size_t k = 0; k < std::size(is); ++k) EXPECT_EQ(j["i"][k].get<std::int64_t>(), is[k]);
  EXPECT_EQ(j["u"].get<std::uint64_t>(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_TRUE(j["inf"].is_null());  // as nlohmann writes a non-finite double
  EXPECT_TRUE(j["nan"].is_null());
}

TEST(JsonOut, AnyStringStaysOneJsonString) {
  using namespace graze;
  const std::string hostile[] = {"plain", "a \"quoted\" \\ back", "line\nbreak\ttab\x01", "caf\xc3\xa9",
                                 "\xff\xfe not utf-8", "</script>", ""};
  for (const auto& s : hostile) {
    JsonOut out;
    out.begin_object().field(s, s).end_object();
    const auto j = nlohmann::json::parse(out.str());  // throws if the text is not JSON
    ASSERT_EQ(j.size(), 1u) << out.str();
    const std::string valid = nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    EXPECT_EQ(j.begin().value().dump(), valid);  // the string itself, or invalid UTF-8 replaced
  }
}

TEST(RoutineStatsState, TextIsAFixedPointOfReadingBack) {
  using namespace graze;
  Case c = sphere_case();
  c.sweep_name = "a \"sweep\" \\ name\n";
  RoutineStats a;
  for (int i = 0; i < 60; ++i) {
    c.sweep = 0.1 * (i % 5);
    add_hit(a, c, i, 1.0 + i * 0x1p-30, -std::ldexp(1.0, -(i % 9)), 0.3 * i);
  }
  const std::string text = a.state_text();
  const RoutineStats back = RoutineStats::from_state(nlohmann::json::parse(text));
  EXPECT_EQ(back.state_text(), text);
  EXPECT_EQ(back.sweep_name, c.sweep_name);
  std::vector<double> keys;
  for (const auto& [k, b] : back.by_sweep) keys.push_back(k);
  ASSERT_EQ(keys.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(keys[i], 0.1 * i);  // the same doubles, in order
}

}  // namespace

namespace {

// Regression: the per-reason cap compared with a moved-from element and kept
// everything (a run of sphere/grazing grew to 1.2 GB).
TEST(Metrics, MisclassifiedCasesAreCappedPerReason) {
  using namespace graze;
  const Routine* r = nullptr;
  for (const auto& x : routines())
    if (x.name == "sphere/textbook/f64") r = &x;
  Case c = sphere_case();
  RoutineStats st;
  ExactAnswer miss;
  miss.verdict = "miss";
  ExactAnswer hit = miss;
  hit.verdict = "hit";
  hit.has_t = true;
  hit.t.f64 = 1;
  Answer yes;
  yes.hit = true;
  yes.t = 1;
  Answer no;
  for (int i = 0; i < 100; ++i) {
    st.add(i, c, evaluate(*r, yes, miss), miss, *r);  // false hits
    st.add(1000 + i, c, evaluate(*r, no, hit), hit, *r);  // false misses
  }
  ASSERT_EQ(st.worst_misclassified.size(), 2 * kWorstKept);
  // By reason name, then case index: the first five false hits, then the
  // first five false misses.
  EXPECT_EQ(st.worst_misclassified[0].index, 0u);
  EXPECT_EQ(st.worst_misclassified[kWorstKept].index, 1000u);
  EXPECT_EQ(st.false_hit, 100u);
}

}  // namespace
