// gen/search.cpp
#include "gen/search.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "gen/geometry.hpp"
#include "src/reasons.hpp"
#include "src/evaluate.hpp"

namespace graze::gen {

namespace {

std::vector<double*> numbers(Case& c) { return c.family->numbers(c); }

// The failure a shrink keeps: a reason (src/reasons.hpp), or empty.
std::string failure_of(const Routine& r, const Outcome& o) { return std::string(failure_reason(*r.family, o)); }

double flip_bit(double x, int bit) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  u ^= 1ull << bit;
  double y;
  std::memcpy(&y, &u, sizeof y);
  return y;
}

// One or two numbers moved: mostly by a relative step x (1 ± 2^-k) with k
// uniform in 1..52 (log-uniform step sizes, from halving to one ulp), else
// by ulp steps, a bit flip, an exponent move, or a copy of another number.
void mutate(Case& c, Rng& g) {
  auto v = numbers(c);
  if (v.empty()) return;
  const int moves = g.below(4) == 0 ? 2 : 1;
  for (int m = 0; m < moves; ++m) {
    double& x = *v[g.below(v.size())];
    const std::uint64_t op = g.below(10);
    if (op < 5) {
      const double step = g.sign() * std::ldexp(1.0, -static_cast<int>(g.range(1, 52)));
      x = x == 0 ? step : x * (1 + step);
    } else if (op < 7) {
      x = geom::ulp_step(x, (g.coin() ? 1 : -1) * (1L << g.range(0, 12)));
    } else if (op < 8) {
      x = flip_bit(x, static_cast<int>(g.range(0, 51)));
    } else if (op < 9) {
      x = std::ldexp(x, static_cast<int>(g.range(-4, 4)));
    } else {
      x = g.sign() * *v[g.below(v.size())];
    }
    if (!std::isfinite(x)) x = 0;
  }
}

struct Elite {
  std::vector<Scored> pool;
  std::size_t size;
  void offer(Scored s) {
    if (s.score < 0) return;
    pool.push_back(std::move(s));
    std::stable_sort(pool.begin(), pool.end(), [](const Scored& a, const Scored& b) { return a.score > b.score; });
    if (pool.size() > size) pool.resize(size);
  }
};

}  // namespace

Scored score(const Case& c, const Routine& r, Objective obj) {
  Scored s;
  s.c = c;
  if (!validate(c).empty()) return s;
  const CaseResult cr = evaluate_case(c, {&r});
  if (cr.per_routine.empty()) return s;
  s.outcome = cr.per_routine[0].outcome;
  const ExactAnswer& ex = r.type == Scalar::f32 ? cr.exact32 : cr.exact64;
  if (s.outcome.cls != Outcome::strict) return s;
  if (obj == Objective::bits) {
    s.score = s.outcome.misclassified() ? format_width(r.type) + 1.0 : (s.outcome.has_error ? s.outcome.err.bits : 0.0);
  } else if (s.outcome.misclassified()) {
    s.score = 1000;
  } else {
    const double g = std::fabs(ex.grazing);
    s.score = std::isnan(g) ? 0.0 : g == 0 ? 60.0 : std::clamp(-std::log2(g), 0.0, 60.0);
  }
  return s;
}

SearchResult sample(const Routine& r, const Generator& g, std::uint64_t seed, std::uint64_t budget, Objective obj) {
  SearchResult res;
  for (std::uint64_t i = 0; i < budget; ++i) {
    Scored s = score(generate(g, seed, i), r, obj);
    ++res.evaluations;
    if (s.score > res.best.score) {
      res.best = std::move(s);
      res.trace.push_back({res.evaluations, res.best.score});
    }
  }
  return res;
}

SearchResult search(const Routine& r, const Generator& g, std::uint64_t seed, std::uint64_t budget, Objective obj) {
  SearchResult res;
  Elite elite{{}, 8};
  auto consider = [&](Scored s) {
    ++res.evaluations;
    if (s.score > res.best.score) {
      res.best = s;
      res.trace.push_back({res.evaluations, res.best.score});
    }
    elite.offer(std::move(s));
  };
  // Phase 1: a quarter of the budget on the generator's own samples (the
  // same ones sampling starts with), so the search is never worse than a
  // quarter-budget sample.
  const std::uint64_t seeds = std::max<std::uint64_t>(8, budget / 4);
  for (std::uint64_t i = 0; i < seeds && res.evaluations < budget; ++i) consider(score(generate(g, seed, i), r, obj));
  // Phase 2: mutate the elite; after 100 evaluations without improvement,
  // 20 fresh samples join it.
  Rng rng(seed, 0x5ea4c4ull);
  std::uint64_t fresh = seeds, since_improvement = 0;
  double best_seen = res.best.score;
  while (res.evaluations < budget) {
    if (elite.pool.empty() || since_improvement > 100) {
      for (int k = 0; k < 20 && res.evaluations < budget; ++k) consider(score(generate(g, seed, fresh++), r, obj));
      since_improvement = 0;
      continue;
    }
    // Tournament of two from the elite.
    const Scored& a = elite.pool[rng.below(elite.pool.size())];
    const Scored& b = elite.pool[rng.below(elite.pool.size())];
    Case child = (a.score >= b.score ? a : b).c;
    mutate(child, rng);
    consider(score(child, r, obj));
    if (res.best.score > best_seen) {
      best_seen = res.best.score;
      since_improvement = 0;
    } else {
      ++since_improvement;
    }
  }
  return res;
}

double complexity(const Case& c0) {
  Case c = c0;
  double total = 0;
  for (double* x : numbers(c)) {
    if (*x == 0) continue;
    int e = 0;
    const double m = std::frexp(*x, &e);
    // Significant bits: 53 less the trailing zeros of the 53-bit significand.
    std::uint64_t M = static_cast<std::uint64_t>(std::ldexp(std::fabs(m), 53));
    int bits = 53;
    while (bits > 1 && (M & 1) == 0) M >>= 1, --bits;
    total += bits + std::abs(e - 1);
  }
  return total;
}

ShrinkResult shrink(const Case& c, const Routine& r, double min_bits) {
  ShrinkResult res;
  res.shrunk = c;
  res.before = res.after = complexity(c);
  const Scored s0 = score(c, r, Objective::bits);
  ++res.evaluations;
  std::string kind = failure_of(r, s0.outcome);
  if (kind.empty()) {
    if (!s0.outcome.has_error || s0.outcome.err.bits <= 0) return res;  // nothing fails
    if (min_bits < 0) min_bits = std::max(1.0, std::floor(s0.outcome.err.bits / 2));
    if (s0.outcome.err.bits < min_bits) return res;
    char buf[32];
    std::snprintf(buf, sizeof buf, "bits>=%g", min_bits);
    kind = buf;
  }
  res.failure = kind;
  res.failed_initially = true;
  auto still_fails = [&](const Case& x) {
    ++res.evaluations;
    const Scored s = score(x, r, Objective::bits);
    if (s.score < 0) return false;
    const std::string f = failure_of(r, s.outcome);
    if (kind.rfind("bits>=", 0) == 0) return f.empty() && s.outcome.has_error && s.outcome.err.bits >= min_bits;
    return f == kind;
  };
  // Whole-case moves first, which keep the geometry: the family's own (a
  // sphere re-centred at the origin), then every number of the geometry
  // scaled by 2^k (exact).
  auto try_accept = [&](const Case& trial) {
    if (complexity(trial) < complexity(res.shrunk) && still_fails(trial)) {
      res.shrunk = trial;
      return true;
    }
    return false;
  };
  for (const Case& t : res.shrunk.family->shrink_moves(res.shrunk)) try_accept(t);
  for (int k : {-64, -16, -4, -1, 1, 4, 16, 64}) {
    Case t = res.shrunk;
    for (double* x : t.family->geometry(t)) *x = std::ldexp(*x, k);
    // An instance's translation scales with the scene (A 2^k v + 2^k b):
    // the world geometry is then exactly the old one scaled.
    if (t.transform)
      for (int i = 0; i < 3; ++i) t.transform->m[4 * i + 3] = std::ldexp(t.transform->m[4 * i + 3], k);
    try_accept(t);
  }
  // Greedy passes over the numbers: each replaced by the simplest candidate
  // that keeps the failure, until nothing changes.
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    const std::size_t n = numbers(res.shrunk).size();
    for (std::size_t i = 0; i < n; ++i) {
      const double x = *numbers(res.shrunk)[i];
      if (x == 0) continue;
      std::vector<double> candidates = {0.0, std::copysign(1.0, x), std::round(x)};
      int e = 0;
      std::frexp(x, &e);
      for (int k = 1; k < 53; ++k) candidates.push_back(std::ldexp(std::round(std::ldexp(x, k - e)), e - k));
      for (double y : candidates) {
        if (y == x || !std::isfinite(y)) continue;
        Case trial = res.shrunk;
        *numbers(trial)[i] = y;
        if (complexity(trial) >= complexity(res.shrunk)) continue;
        if (still_fails(trial)) {
          res.shrunk = trial;
          changed = true;
          break;
        }
      }
    }
    if (!changed) break;
  }
  res.after = complexity(res.shrunk);
  return res;
}

}  // namespace graze::gen
