// exact/filter/decisions.hpp — the decisions the filters make, registered by name and counted.
// Part of the filters' toolkit (exact/filter.hpp has the model and the
// proofs' conventions); internal to exact/.
#pragma once



namespace graze::exact::filter {

// A decision a filter makes (a name such as "quadric.signs"), counted where
// it is attempted (exact::decision_counts()). Each family's file registers
// its own decisions by name when the program starts (a namespace-scope
// object each, in namespace exact::decision): no central list to edit for a
// new family.
class Decision {
 public:
  explicit Decision(const char* name);  // exact/filter.cpp; one object per name
  int id() const { return id_; }

 private:
  int id_;
};
inline constexpr int kMaxDecisions = 64;
const char* decision_name(int id);  // of a registered decision
int decisions_registered();

void count(const Decision& d, bool filtered, unsigned long long n = 1);  // exact/filter.cpp
// Counts d and passes ok through.
inline bool decided(const Decision& d, bool ok) {
  count(d, ok);
  return ok;
}
// A decision made once per item of a loop (a mesh's triangles), counted
// locally and added to the shared counters once, when it goes out of scope:
// an atomic add per item would be contended between the worker threads.
struct Tally {
  const Decision& d;
  unsigned long long yes = 0, no = 0;
  explicit Tally(const Decision& d_) : d(d_) {}
  bool operator()(bool ok) {
    ++(ok ? yes : no);
    return ok;
  }
  ~Tally() {
    if (yes) count(d, true, yes);
    if (no) count(d, false, no);
  }
  Tally(const Tally&) = delete;
  Tally& operator=(const Tally&) = delete;
};

}  // namespace graze::exact::filter
