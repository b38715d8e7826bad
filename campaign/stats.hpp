// campaign/stats.hpp — the figures aggregated over a run (docs/reference.md, "Contract:
// metrics"): bounded mergeable histograms, per-routine statistics, their
// JSON summary and their saved state.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/judgement.hpp"

namespace graze {

// A 95% Wilson score interval for k successes in n trials.
struct Interval {
  double rate = 0, lo = 0, hi = 0;
};
Interval wilson(std::uint64_t k, std::uint64_t n);

// A bounded, mergeable record of a distribution of errors, so that a run of
// any length keeps constant memory and shards merge in any order to the same
// figures. Errors are kept by ulps: exactly below 2^16 ulps, in bins of
// 1/64 bit above (quantiles there are the bin's lower edge, within 1.1%);
// for plain bit counts (cancellation, per-bucket errors), in bins of 1/8
// bit. The mean is a
// fixed-point sum (2^-32 bit), exact under reordering; the max is exact.
class Hist {
 public:
  enum Mode { ulps, bits };
  explicit Hist(Mode m = ulps) : mode_(m) {}
  void add_ulps(double ulps, double bits);  // mode ulps
  void add_bits(double bits);               // mode bits
  void merge(const Hist& h);
  std::uint64_t count() const { return n_; }
  double mean_bits() const;
  double max_bits() const { return max_bits_; }
  double max_ulps() const { return max_ulps_; }
  double quantile_bits(double q) const;
  double quantile_ulps(double q) const;
  // [[bits, count], ...] in bins of `width` bits (lower edges).
  nlohmann::json histogram(double width) const;
  // The saved state, as JSON text (RoutineStats::state_text), and back.
  void write_state(class JsonOut& out) const;
  static Hist from_state(const nlohmann::json& j);

 private:
  std::int64_t key_of(double ulps, double bits) const;
  double ulps_of(std::int64_t key) const;
  double bits_of(std::int64_t key) const;
  std::int64_t quantile_key(double q) const;
  // Keys 0..kSmall−1 (0 to 63 ulps, the common case) are counted in an
  // array and folded into bins_ before any read: no map insertion per case
  // and histogram.
  static constexpr int kSmall = 64;
  // Larger keys wait in a buffer, folded in sorted runs (no map insertion
  // per case either); the
  // buffer holds at least 256 keys and a quarter of the bins, so that each
  // fold's linear merge costs O(1) per key added.
  static constexpr std::size_t kPending = 256;
  mutable std::vector<std::int64_t> pending_;
  void fold() const;
  void fold_if_full() const {
    if (pending_.size() >= std::max(kPending, bins_.size() / 4)) fold();
  }
  Mode mode_;
  // 32-bit counts (a histogram is touched once per case and routine: the
  // half-size array keeps more of a chunk's figures in cache), folded before
  // any would reach 2^32 − 1.
  static constexpr std::uint32_t kSmallMax = 0xffffffffu;
  mutable std::array<std::uint32_t, kSmall> small_{};
  mutable bool small_used_ = false;
  // (key, count), sorted by key, keys distinct: merged linearly (a map's
  // node allocations were a third of a grazing-sphere campaign by perf).
  using Bins = std::vector<std::pair<std::int64_t, std::uint64_t>>;
  mutable Bins bins_;
  static void merge_into(Bins& into, const Bins& from);
  std::uint64_t n_ = 0;
  __int128 sum_ = 0;  // Σ round(bits · 2^32)
  double max_bits_ = 0, max_ulps_ = 0;
};

// Figures over a run for one routine. Deterministic whatever the order in
// which cases were added (shards merged in any order give the same figures).
struct Bucket {
  std::uint64_t cases = 0, strict = 0, misclassified = 0, false_hit = 0, false_miss = 0, errors = 0;
  std::uint64_t boundary = 0, boundary_hits = 0;
  Hist bits{Hist::bits};  // 1/8-bit bins: a bucket reports mean, p99 and max
  void add(const Outcome& o);
  void merge(const Bucket& b);
};

// A map from a few hundred keys at most (a sweep's values, a grazing
// parameter's binades) to buckets: the keys in a sorted vector, found by
// binary search over them alone (a few cache lines), each with the index of
// its value in a vector the values are only appended to, so that a new key
// moves 16-byte entries, not ~600-byte buckets, and no node is walked.
// Iterates in key
// order, as std::map did (the summaries and states depend on it), giving
// (key, value) pairs of references. K's operator< must be a strict weak
// order on the keys used (the callers exclude NaN).
template <class K, class V>
class SortedMap {
  using Entry = std::pair<K, std::size_t>;

 public:
  V& operator[](const K& k) {
    // A key seen lately is found in a small direct-mapped table of keys and
    // value indices (the values never move) before the binary search: a
    // case's bucket is looked up once per routine, and the search was 5% of
    // a sphere campaign by perf.
    Recent& slot = recent_[slot_of(k)];
    if (slot.index != kNone && !(slot.key < k) && !(k < slot.key)) return values_[slot.index];
    const auto it = std::lower_bound(keys_.begin(), keys_.end(), k,
                                     [](const Entry& e, const K& key) { return e.first < key; });
    if (it != keys_.end() && !(k < it->first)) {
      slot = {k, it->second};
      return values_[it->second];
    }
    slot = {k, values_.size()};
    keys_.insert(it, Entry{k, values_.size()});
    return values_.emplace_back();
  }
  template <class M>
  class Iter {
   public:
    Iter(M* m, std::size_t i) : m_(m), i_(i) {}
    auto operator*() const {
      const Entry& e = m_->keys_[i_];
      return std::pair<const K&, decltype(m_->values_[0])>(e.first, m_->values_[e.second]);
    }
    Iter& operator++() {
      ++i_;
      return *this;
    }
    bool operator!=(const Iter& o) const { return i_ != o.i_; }

   private:
    M* m_;
    std::size_t i_;
  };
  Iter<const SortedMap> begin() const { return {this, 0}; }
  Iter<const SortedMap> end() const { return {this, keys_.size()}; }
  std::size_t size() const { return keys_.size(); }
  bool empty() const { return keys_.empty(); }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  static constexpr std::size_t kRecent = 32;
  struct Recent {
    K key{};
    std::size_t index = kNone;
  };
  static std::size_t slot_of(const std::pair<int, int>& k) {
    return (static_cast<std::size_t>(k.first + 1) * 7 + static_cast<std::size_t>(k.second)) % kRecent;
  }
  static std::size_t slot_of(double k) {
    std::uint64_t b = 0;
    std::memcpy(&b, &k, sizeof b);
    return static_cast<std::size_t>((b * 0x9E3779B97F4A7C15ULL) >> 59) % kRecent;
  }
  std::vector<Entry> keys_;
  std::vector<V> values_;
  std::array<Recent, kRecent> recent_{};
};

struct WorstCase {
  std::uint64_t index = 0;  // order of the case in the run: ties go to the first
  double bits = 0;
  std::string reason;  // src/reasons.hpp
  // The case's JSON (when kept) and its "graze" annotation. A candidate
  // keeps the annotation's figures (`note`) until it is read (item_json):
  // most candidates are displaced before their chunk ends, and building
  // JSON for each was a campaign's largest allocation (perf).
  mutable nlohmann::json item;
  struct Note {
    const Routine* routine = nullptr;  // set while the annotation is not made
    std::string verdict;
    bool has_error = false;
    double bits = 0, ulps = 0;
    long double routine_t = 0, exact_t = 0;
    double cancellation_bits = 0, grazing = 0;
  };
  mutable Note note;
  // `item` with its annotation made (once).
  const nlohmann::json& item_json() const;
};

struct RoutineStats {
  std::uint64_t cases = 0, strict = 0, boundary = 0, invalid = 0;
  std::uint64_t false_hit = 0, false_miss = 0, wrong_root = 0;
  std::uint64_t wrong_other = 0;    // a family's own misclassifications (Outcome::wrong_other: a scene's wrong object)
  std::uint64_t boundary_hits = 0;  // boundary cases the routine called a hit
  std::map<std::string, std::uint64_t> figures;  // the family's own figures, by name (Figure::name)
  // Audited code: no answer (a signal or an exit, the timeout, a return value
  // outside the ABI), and the environment left changed.
  std::uint64_t crashes = 0, timeouts = 0, bad_returns = 0, fpenv = 0;
  std::uint64_t nan_answers = 0;  // answers holding a NaN (Outcome::nan_answer), any class
  // Cases the exact oracle did not decide within --case-budget (no verdict).
  std::uint64_t over_budget = 0;
  // Cases outside the routine's stated contract (GRAZE_NO_INSIDE): not judged.
  std::uint64_t outside_contract = 0;
  Hist errors{Hist::ulps};
  Hist cancellation{Hist::bits};
  Hist input_ulps{Hist::ulps};  // exact answer moved by rounding the inputs to the type
  // The routine's own time per case, one value per chunk, in picoseconds
  // (its loop over the chunk's cases alone, away from the oracle; noisy:
  // the machine is shared). Not a figure: summaries put it under "timing".
  Hist cost{Hist::ulps};
  std::uint64_t input_verdict_changes = 0, input_compared = 0;
  // Iterative routines: the cases that counted evaluations, their sum and
  // the largest count (summary "iterations": mean and max).
  std::uint64_t iteration_cases = 0, iteration_sum = 0, iteration_max = 0;
  // Transformed cases: the judged normals (summary "normal"), the flipped
  // ones, their errors in ε of the type, and the largest angle.
  std::uint64_t normal_cases = 0, normal_flipped = 0;
  Hist normal_ulps{Hist::ulps};
  double normal_angle_max = 0;
  SortedMap<std::pair<int, int>, Bucket> by_grazing;  // (side, floor(log2|g|))
  SortedMap<double, Bucket> by_sweep;
  std::string sweep_name;
  std::vector<WorstCase> worst_errors, worst_misclassified;
  // When false, a worst case keeps its index and annotation only (item
  // {"graze": ...}) and the caller puts the case back at the end: a run
  // of given cases does, so that a 10^5-triangle mesh is not copied into
  // every routine's list while the run goes on. Not saved.
  bool keep_case_json = true;

  void add(std::uint64_t index, const Case& c, const Outcome& o, const ExactAnswer& ex, const Routine& r);
  void merge(RoutineStats&& other);
  nlohmann::json summary(const Routine& r) const;
  // The whole state (for a findings store), by name, and back. from_state
  // reads this format (kStateFormat) and migrates format 1 (positional
  // counters, graze 0.1 stores); any other throws StateError naming both.
  nlohmann::json state() const;
  std::string state_text() const;  // the same, as JSON text (what a store saves)
  static RoutineStats from_state(const nlohmann::json& j);
};

// Every plain counter of RoutineStats (and of Bucket), once: merged, saved
// and read by this name, and with in_summary a key of the summary by the
// same name (a counter added here needs no other edit; a state saved before
// it existed reads it as 0).
template <class S>
struct CounterOf {
  const char* name;
  std::uint64_t S::*field;
  bool in_summary;
};
using Counter = CounterOf<RoutineStats>;
inline constexpr Counter kCounters[] = {
    {"cases", &RoutineStats::cases, true},
    {"strict", &RoutineStats::strict, true},
    {"boundary", &RoutineStats::boundary, true},
    {"invalid", &RoutineStats::invalid, true},
    {"false_hit", &RoutineStats::false_hit, true},
    {"false_miss", &RoutineStats::false_miss, true},
    {"wrong_root", &RoutineStats::wrong_root, true},
    {"wrong_other", &RoutineStats::wrong_other, false},  // under the family's figure (wrong_objects) and misclassified
    {"boundary_hits", &RoutineStats::boundary_hits, true},
    {"input_verdict_changes", &RoutineStats::input_verdict_changes, false},  // under input_rounding
    {"input_compared", &RoutineStats::input_compared, false},
    {"crashes", &RoutineStats::crashes, true},
    {"timeouts", &RoutineStats::timeouts, true},
    {"bad_returns", &RoutineStats::bad_returns, true},
    {"fpenv", &RoutineStats::fpenv, true},
    {"nan_answers", &RoutineStats::nan_answers, true},
    {"over_budget", &RoutineStats::over_budget, true},
    {"outside_contract", &RoutineStats::outside_contract, true},
    {"iteration_cases", &RoutineStats::iteration_cases, false},  // under iterations
    {"iteration_sum", &RoutineStats::iteration_sum, false},
    {"normal_cases", &RoutineStats::normal_cases, false},  // under normal
    {"normal_flipped", &RoutineStats::normal_flipped, false},
};
// In the order of format 1's positional list.
inline constexpr CounterOf<Bucket> kBucketCounters[] = {
    {"cases", &Bucket::cases, true},           {"strict", &Bucket::strict, true},
    {"misclassified", &Bucket::misclassified, true}, {"false_hit", &Bucket::false_hit, true},
    {"false_miss", &Bucket::false_miss, true}, {"errors", &Bucket::errors, false},
    {"boundary", &Bucket::boundary, true},     {"boundary_hits", &Bucket::boundary_hits, true},
};

inline constexpr std::size_t kWorstKept = 5;
inline constexpr std::size_t kFaultsKept = 1000;  // per reason and chunk: every crash and timeout
inline constexpr int kStateFormat = 2;

struct StateError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace graze
