// campaign/stats.cpp
#include "campaign/stats.hpp"

#include "campaign/json_out.hpp"

#include <algorithm>
#include <cmath>

#include "src/reasons.hpp"

namespace graze {

Interval wilson(std::uint64_t k, std::uint64_t n) {
  Interval iv;
  if (n == 0) return iv;
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, nn = static_cast<double>(n);
  const double den = 1 + z * z / nn;
  const double centre = (p + z * z / (2 * nn)) / den;
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / den;
  iv.rate = p;
  // In exact arithmetic lo = 0 at k = 0 and hi = 1 at k = n; in double the
  // closed form leaves ~1e-19 there (centre and half round differently), a
  // lower bound above the rate itself. The interval holds the rate.
  iv.lo = k == 0 ? 0.0 : std::clamp(centre - half, 0.0, p);
  iv.hi = k == n ? 1.0 : std::clamp(centre + half, p, 1.0);
  return iv;
}

// ---------------------------------------------------------------- Hist

namespace {
constexpr double kExactUlps = 65536;  // below: one bin per ulp count
constexpr double kBinsPerBit = 64;     // errors (mode ulps, above 2^16 ulps)
constexpr double kCoarseBinsPerBit = 8;  // plain bit counts: cancellation, per-bucket errors
constexpr double kFixed = 4294967296.0;  // 2^32
// std::llround(x) (halves away from zero) without the library call (a
// call per value added): |x| < 2^62 truncated, plus one where the part cut
// off, exact below 2^52 and 0 above, is at least a half.
inline std::int64_t round_half_away(double x) {
  const double a = std::fabs(x);
  if (!(a < 0x1p62)) return std::llround(x);
  auto i = static_cast<std::int64_t>(a);
  if (a - static_cast<double>(i) >= 0.5) ++i;
  return x < 0 ? -i : i;
}
}  // namespace

std::int64_t Hist::key_of(double ulps, double bits) const {
  if (mode_ == Hist::ulps && ulps < kExactUlps) return static_cast<std::int64_t>(ulps);
  const double base = mode_ == Hist::ulps ? 16.0 : 0.0;
  const double per = mode_ == Hist::ulps ? kBinsPerBit : kCoarseBinsPerBit;
  const std::int64_t k = static_cast<std::int64_t>(std::floor((bits - base) * per));
  return (mode_ == Hist::ulps ? static_cast<std::int64_t>(kExactUlps) : 0) + std::max<std::int64_t>(k, 0);
}
double Hist::bits_of(std::int64_t key) const {
  if (mode_ == Hist::ulps) {
    if (key < static_cast<std::int64_t>(kExactUlps)) return std::log2(1.0 + static_cast<double>(key));
    return 16.0 + static_cast<double>(key - static_cast<std::int64_t>(kExactUlps)) / kBinsPerBit;
  }
  return static_cast<double>(key) / kCoarseBinsPerBit;
}
double Hist::ulps_of(std::int64_t key) const {
  if (key < static_cast<std::int64_t>(kExactUlps)) return static_cast<double>(key);
  return std::exp2(bits_of(key)) - 1;
}
// Two sorted bin lists into one, counts of a key summed, in place: where
// every key of `from` is already in `into` (the common case once a run is
// under way) the counts are added where they stand; otherwise `into` grows
// to the union's size and is merged from the back, each entry written at or
// after the place it is read from. A new vector per merge (and the page
// faults of fresh memory) was a tenth of a grazing-sphere campaign (perf).
void Hist::merge_into(Bins& into, const Bins& from) {
  if (from.empty()) return;
  if (into.empty()) {
    into = from;
    return;
  }
  std::size_t common = 0;
  for (auto a = into.cbegin(), b = from.cbegin(); a != into.cend() && b != from.cend();) {
    if (a->first < b->first) ++a;
    else if (b->first < a->first) ++b;
    else ++common, ++a, ++b;
  }
  if (common == from.size()) {
    auto a = into.begin();
    for (const auto& [k, c] : from) {
      while (a->first < k) ++a;
      a->second += c;
    }
    return;
  }
  std::size_t i = into.size(), j = from.size(), w = into.size() + from.size() - common;
  into.resize(w);
  while (j > 0) {
    if (i > 0 && into[i - 1].first > from[j - 1].first) {
      into[--w] = into[--i];
    } else if (i > 0 && into[i - 1].first == from[j - 1].first) {
      into[--w] = {into[i - 1].first, into[i - 1].second + from[j - 1].second};
      --i, --j;
    } else {
      into[--w] = from[--j];
    }
  }
  // What is left of `into` (its first i entries) is where it belongs: w == i.
}
void Hist::fold() const {
  if (!small_used_ && pending_.empty()) return;
  // The small keys (0..kSmall−1, ascending), then the pending ones (none of
  // them small) sorted, one entry per run: distinct keys, sorted as they
  // come unless a key were negative (key_of never gives one). Built in a
  // scratch list of the thread's, kept between folds.
  thread_local Bins add;
  add.clear();
  if (small_used_) {
    for (int k = 0; k < kSmall; ++k)
      if (small_[k]) add.push_back({k, small_[k]}), small_[k] = 0;
    small_used_ = false;
  }
  std::sort(pending_.begin(), pending_.end());
  for (std::size_t i = 0; i < pending_.size();) {
    std::size_t j = i;
    while (j < pending_.size() && pending_[j] == pending_[i]) ++j;
    add.push_back({pending_[i], j - i});
    i = j;
  }
  pending_.clear();
  if (!std::is_sorted(add.begin(), add.end())) std::sort(add.begin(), add.end());
  merge_into(bins_, add);
}
void Hist::add_ulps(double ulps, double bits) {
  const std::int64_t k = key_of(ulps, bits);
  if (k >= 0 && k < kSmall) {
    small_used_ = true;
    if (++small_[static_cast<std::size_t>(k)] == kSmallMax) fold();
  } else {
    pending_.push_back(k);
    fold_if_full();
  }
  ++n_;
  sum_ += static_cast<__int128>(round_half_away(bits * kFixed));
  max_bits_ = std::max(max_bits_, bits);
  max_ulps_ = std::max(max_ulps_, ulps);
}
void Hist::add_bits(double bits) { add_ulps(0, bits); }
void Hist::merge(const Hist& h) {
  // h's small counts and pending keys join this one's as if added here
  // (h is left as it was); its bins are merged.
  if (h.small_used_) {
    // Each count is below kSmallMax; where two would reach it, this one's
    // are folded into its bins first.
    for (int k = 0; k < kSmall; ++k)
      if (std::uint64_t{small_[k]} + h.small_[k] >= kSmallMax) {
        fold();
        break;
      }
    for (int k = 0; k < kSmall; ++k) small_[k] += h.small_[k];
    small_used_ = true;
  }
  pending_.insert(pending_.end(), h.pending_.begin(), h.pending_.end());
  fold_if_full();
  merge_into(bins_, h.bins_);
  n_ += h.n_;
  sum_ += h.sum_;
  max_bits_ = std::max(max_bits_, h.max_bits_);
  max_ulps_ = std::max(max_ulps_, h.max_ulps_);
}
double Hist::mean_bits() const {
  return n_ == 0 ? 0.0 : static_cast<double>(static_cast<long double>(sum_) / kFixed / static_cast<long double>(n_));
}
// Nearest rank: the key holding the ceil(q n)-th value.
std::int64_t Hist::quantile_key(double q) const {
  fold();
  std::uint64_t rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n_)));
  rank = std::max<std::uint64_t>(rank, 1);
  std::uint64_t seen = 0;
  for (const auto& [k, c] : bins_) {
    seen += c;
    if (seen >= rank) return k;
  }
  return bins_.empty() ? 0 : bins_.back().first;
}
double Hist::quantile_bits(double q) const {
  if (n_ == 0) return 0;
  const std::int64_t k = quantile_key(q);
  return mode_ == Hist::ulps && k < static_cast<std::int64_t>(kExactUlps) ? bits_of(k) : std::min(bits_of(k), max_bits_);
}
nlohmann::json Hist::histogram(double width) const {
  fold();
  std::map<std::int64_t, std::uint64_t> coarse;
  for (const auto& [k, c] : bins_) coarse[static_cast<std::int64_t>(std::floor(bits_of(k) / width))] += c;
  nlohmann::json a = nlohmann::json::array();
  for (const auto& [k, c] : coarse) a.push_back({static_cast<double>(k) * width, c});
  return a;
}

double Hist::quantile_ulps(double q) const {
  if (n_ == 0) return 0;
  return std::min(ulps_of(quantile_key(q)), max_ulps_);
}
void Hist::write_state(JsonOut& out) const {
  fold();
  // The sum as two 64-bit halves (JSON has no 128-bit integers).
  const unsigned __int128 u = static_cast<unsigned __int128>(sum_);
  out.begin_object()
      .field("mode", mode_ == Hist::ulps ? "ulps" : "bits")
      .field("n", n_)
      .field("sum_hi", static_cast<std::uint64_t>(u >> 64))
      .field("sum_lo", static_cast<std::uint64_t>(u))
      .field("max_bits", max_bits_)
      .field("max_ulps", max_ulps_)
      .key("bins")
      .begin_array();
  for (const auto& [k, c] : bins_) out.begin_array().value(k).value(c).end_array();
  out.end_array().end_object();
}
Hist Hist::from_state(const nlohmann::json& j) {
  Hist h(j.at("mode") == "ulps" ? Hist::ulps : Hist::bits);
  h.n_ = j.at("n").get<std::uint64_t>();
  const unsigned __int128 u = (static_cast<unsigned __int128>(j.at("sum_hi").get<std::uint64_t>()) << 64) |
                              j.at("sum_lo").get<std::uint64_t>();
  h.sum_ = static_cast<__int128>(u);
  h.max_bits_ = j.at("max_bits").get<double>();
  h.max_ulps_ = j.at("max_ulps").get<double>();
  // As a map would take them: sorted by key, the last count of a repeated key.
  std::map<std::int64_t, std::uint64_t> bins;
  for (const auto& kc : j.at("bins")) bins[kc[0].get<std::int64_t>()] = kc[1].get<std::uint64_t>();
  h.bins_.assign(bins.begin(), bins.end());
  return h;
}

const nlohmann::json& WorstCase::item_json() const {
  if (const Routine* r = note.routine) {
    nlohmann::json why = {{"routine", r->name}, {"reason", reason}, {"verdict", note.verdict}};
    if (note.has_error) {
      why["bits"] = note.bits;
      why["ulps"] = note.ulps;
      why["routine_t"] = hex_in(r->type, note.routine_t);
      why["exact_t"] = hex_in(r->type, note.exact_t);
    }
    if (std::isfinite(note.cancellation_bits)) why["cancellation_bits"] = note.cancellation_bits;
    if (!std::isnan(note.grazing)) why["grazing"] = note.grazing;
    item["graze"] = std::move(why);
    note = {};
  }
  return item;
}

void Bucket::add(const Outcome& o) {
  ++cases;
  if (o.cls == Outcome::boundary) {
    ++boundary;
    boundary_hits += o.boundary_hit;
  }
  if (o.cls != Outcome::strict) return;
  ++strict;
  if (o.misclassified()) ++misclassified;
  if (o.false_hit) ++false_hit;
  if (o.false_miss) ++false_miss;
  if (o.has_error) {
    ++errors;
    bits.add_bits(o.err.bits);
  }
}

void Bucket::merge(const Bucket& b) {
  for (const auto& c : kBucketCounters) this->*c.field += b.*c.field;
  bits.merge(b.bits);
}

namespace {

bool worse(const WorstCase& a, const WorstCase& b) {
  if (a.bits != b.bits) return a.bits > b.bits;
  return a.index < b.index;
}

// How many cases of a reason a chunk keeps: kWorstKept, but every fault of
// audited code (a crash, a timeout: each is a finding to replay), up to a
// bound that keeps memory constant.
std::size_t kept_of(std::string_view reason) { return is_fault(reason) ? kFaultsKept : kWorstKept; }

// The first kept_of(reason) of each reason (by case index), so that rare
// reasons (cracks) are not crowded out by common ones (false hits).
void keep_first_per_reason(std::vector<WorstCase>& v, WorstCase w) {
  v.push_back(std::move(w));
  std::stable_sort(v.begin(), v.end(), [](const WorstCase& a, const WorstCase& b) {
    return a.reason != b.reason ? a.reason < b.reason : a.index < b.index;
  });
  std::vector<WorstCase> out;
  std::size_t run = 0;
  std::string previous;
  for (std::size_t i = 0; i < v.size(); ++i) {
    run = (i > 0 && v[i].reason == previous) ? run + 1 : 0;
    previous = v[i].reason;  // before v[i] is moved from
    if (run < kept_of(v[i].reason)) out.push_back(std::move(v[i]));
  }
  v = std::move(out);
}

// Whether keep_first_per_reason would keep a case of this reason and index.
bool would_keep_first(const std::vector<WorstCase>& v, std::string_view reason, std::uint64_t index) {
  std::size_t n = 0;
  std::uint64_t last = 0;
  for (const auto& w : v)
    if (w.reason == reason) ++n, last = std::max(last, w.index);
  return n < kept_of(reason) || index < last;
}

template <class Less>
void keep(std::vector<WorstCase>& v, WorstCase w, Less less) {
  v.push_back(std::move(w));
  std::sort(v.begin(), v.end(), less);
  if (v.size() > kWorstKept) v.resize(kWorstKept);
}


nlohmann::json interval_json(const Interval& iv) { return {{"rate", iv.rate}, {"lo", iv.lo}, {"hi", iv.hi}}; }

nlohmann::json bucket_json(const Bucket& b) {
  nlohmann::json j;
  for (const auto& c : kBucketCounters)
    if (c.in_summary) j[c.name] = b.*c.field;
  j["misclassified_rate"] = interval_json(wilson(b.misclassified, b.strict));
  j["bits"] = {{"mean", b.bits.mean_bits()}, {"max", b.bits.max_bits()}, {"p99", b.bits.quantile_bits(0.99)}};
  return j;
}

}  // namespace

void RoutineStats::add(std::uint64_t index, const Case& c, const Outcome& o, const ExactAnswer& ex, const Routine& r) {
  ++cases;
  if (!c.sweep_name.empty() && sweep_name != c.sweep_name) sweep_name = c.sweep_name;
  fpenv += o.fpenv != 0;
  nan_answers += o.nan_answer;
  if (o.has_normal) {
    ++normal_cases;
    normal_flipped += o.normal_flipped;
    normal_ulps.add_ulps(o.normal_ulps, std::log2(1 + o.normal_ulps));
    normal_angle_max = std::max(normal_angle_max, o.normal_angle);
  }
  if (o.iterations >= 0) {
    const auto n = static_cast<std::uint64_t>(o.iterations);
    ++iteration_cases;
    iteration_sum += n;
    iteration_max = std::max(iteration_max, n);
  }
  switch (o.cls) {
    case Outcome::faulted:
      switch (fault_of(o.fault)) {
        case Fault::crash: ++crashes; break;
        case Fault::timeout: ++timeouts; break;
        case Fault::bad_return: ++bad_returns; break;
      }
      break;
    case Outcome::invalid:
      if (o.outside_contract) {
        ++outside_contract;
        return;
      }
      if (!o.over_budget) {
        ++invalid;
        return;
      }
      ++over_budget;  // kept among the findings below (its reason), with nothing else counted
      break;
    case Outcome::boundary:
      ++boundary;
      boundary_hits += o.boundary_hit;
      break;
    case Outcome::strict: ++strict; break;
  }
  if (o.false_hit) ++false_hit;
  if (o.false_miss) ++false_miss;
  if (o.wrong_root) ++wrong_root;
  if (o.wrong_other) ++wrong_other;
  if (o.figures) {
    const auto& figs = r.family->figures();
    for (std::size_t i = 0; i < figs.size(); ++i)
      if (o.has(i)) ++figures[figs[i].name];
  }
  if (o.cls == Outcome::strict && std::isfinite(ex.cancellation_bits)) cancellation.add_bits(ex.cancellation_bits);
  if (o.has_error) errors.add_ulps(o.err.ulps, o.err.bits);
  if (!std::isnan(ex.grazing)) {
    const double g = ex.grazing;
    const int side = g < 0 ? -1 : (g > 0 ? 1 : 0);
    const int e = g == 0 ? 0 : std::ilogb(g);
    by_grazing[{side, e}].add(o);
  }
  if (!std::isnan(c.sweep)) by_sweep[c.sweep].add(o);

  auto item = [&](std::string_view reason) {
    WorstCase w;
    w.index = index;
    w.bits = o.has_error ? o.err.bits : 0;
    w.reason = std::string(reason);
    w.item = keep_case_json ? to_json(c) : nlohmann::json::object();
    w.note = {&r, ex.verdict, o.has_error, o.err.bits, o.err.ulps, o.routine_t, o.exact_t, ex.cancellation_bits, ex.grazing};
    return w;
  };
  // The case's JSON is built only when it will be kept (a third of the cases
  // can be misclassified; the cap keeps five of each reason).
  const std::string reason = failure_reason(*r.family, o);
  if (!reason.empty()) {
    if (would_keep_first(worst_misclassified, reason, index)) keep_first_per_reason(worst_misclassified, item(reason));
  }
  // Only a case that `worse` would sort before the last one kept (the
  // case's JSON is built only then): a tie in bits with a later index never
  // displaces it.
  else if (o.has_error && o.err.bits > 0 &&
           (worst_errors.size() < kWorstKept || o.err.bits > worst_errors.back().bits ||
            (o.err.bits == worst_errors.back().bits && index < worst_errors.back().index)))
    keep(worst_errors, item(kErrorReason), worse);
}

void RoutineStats::merge(RoutineStats&& b) {
  for (const Counter& c : kCounters) this->*c.field += b.*c.field;
  iteration_max = std::max(iteration_max, b.iteration_max);
  normal_angle_max = std::max(normal_angle_max, b.normal_angle_max);
  normal_ulps.merge(b.normal_ulps);
  for (const auto& [k, n] : b.figures) figures[k] += n;
  errors.merge(b.errors);
  cancellation.merge(b.cancellation);
  input_ulps.merge(b.input_ulps);
  cost.merge(b.cost);
  for (const auto& [k, v] : b.by_grazing) by_grazing[k].merge(v);
  for (const auto& [k, v] : b.by_sweep) by_sweep[k].merge(v);
  if (sweep_name.empty()) sweep_name = b.sweep_name;
  for (auto& w : b.worst_errors) keep(worst_errors, std::move(w), worse);
  for (auto& w : b.worst_misclassified) keep_first_per_reason(worst_misclassified, std::move(w));
}

nlohmann::json RoutineStats::summary(const Routine& r) const {
  using nlohmann::json;
  const std::uint64_t mis = false_hit + false_miss + wrong_root + wrong_other;
  json j;
  j["routine"] = r.name;
  j["family"] = std::string(r.family->name());
  j["variant"] = r.variant;
  j["type"] = std::string(to_string(r.type));
  for (const Counter& c : kCounters)
    if (c.in_summary) j[c.name] = this->*c.field;
  if (iteration_cases > 0)
    j["iterations"] = {{"cases", iteration_cases},
                       {"mean", static_cast<double>(iteration_sum) / static_cast<double>(iteration_cases)},
                       {"max", iteration_max}};
  if (normal_cases > 0)
    j["normal"] = {{"cases", normal_cases},
                   {"flipped", normal_flipped},
                   {"flipped_rate", interval_json(wilson(normal_flipped, normal_cases))},
                   {"angle_max", normal_angle_max},
                   {"ulps", {{"median", normal_ulps.quantile_ulps(0.5)}, {"p99", normal_ulps.quantile_ulps(0.99)},
                             {"max", normal_ulps.max_ulps()}}}};
  j["misclassified"] = mis;
  j["misclassified_rate"] = interval_json(wilson(mis, strict));
  auto count_of = [&](const std::string& name) {
    auto it = figures.find(name);
    return it == figures.end() ? std::uint64_t{0} : it->second;
  };
  for (const Figure& f : r.family->figures()) {
    if (!r.family->counts(r, f)) continue;
    j[f.count_key] = count_of(f.name);
    if (!f.rate_of.empty()) {
      j[f.rate_key] = interval_json(wilson(count_of(f.name), count_of(f.rate_of)));
    }
  }
  j["errors_measured"] = errors.count();
  j["ulps"] = {{"max", errors.max_ulps()}, {"median", errors.quantile_ulps(0.5)}, {"p99", errors.quantile_ulps(0.99)}};
  j["bits"] = {{"mean", errors.mean_bits()}, {"max", errors.max_bits()}, {"p99", errors.quantile_bits(0.99)},
               {"median", errors.quantile_bits(0.5)}};
  j["cancellation_bits"] = {{"max", cancellation.max_bits()}, {"mean", cancellation.mean_bits()},
                            {"p99", cancellation.quantile_bits(0.99)}};
  j["cancellation_histogram"] = cancellation.histogram(1.0);
  j["input_rounding"] = {{"compared", input_compared},
                         {"verdict_changes", input_verdict_changes},
                         {"ulps", {{"max", input_ulps.max_ulps()}, {"median", input_ulps.quantile_ulps(0.5)},
                                   {"p99", input_ulps.quantile_ulps(0.99)}}}};
  json g = json::array();
  for (const auto& [k, b] : by_grazing) {
    json e = bucket_json(b);
    e["side"] = k.first < 0 ? "hit" : (k.first > 0 ? "miss" : "tangent");
    e["log2_grazing"] = k.first == 0 ? json(nullptr) : json(k.second);
    g.push_back(e);
  }
  j["by_grazing"] = g;
  if (!by_sweep.empty()) {
    json s = json::array();
    for (const auto& [k, b] : by_sweep) {
      json e = bucket_json(b);
      e["value"] = k;
      s.push_back(e);
    }
    j["by_sweep"] = {{"name", sweep_name}, {"buckets", s}};
  }
  json w = json::array();
  for (const auto& x : worst_misclassified) w.push_back(x.item_json());
  for (const auto& x : worst_errors) w.push_back(x.item_json());
  j["worst"] = w;
  return j;
}

}  // namespace graze
