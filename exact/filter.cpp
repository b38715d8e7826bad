// exact/filter.cpp — the filters' process-wide decision counters.
#include "exact/filter.hpp"

namespace graze::exact {

namespace {
constexpr int kDecisions = static_cast<int>(filter::Decision::count);
std::atomic<unsigned long long> g_counts[kDecisions][2];
}  // namespace

namespace filter {
void count(Decision d, bool filtered, unsigned long long n) {
  g_counts[static_cast<int>(d)][filtered ? 0 : 1].fetch_add(n, std::memory_order_relaxed);
}
}  // namespace filter

std::string_view to_string(Method m) {
  switch (m) {
    case Method::fast: return "fast";
    case Method::reference: return "reference";
    case Method::filtered: return "filtered";
  }
  return "?";
}

std::vector<DecisionCount> decision_counts() {
  std::vector<DecisionCount> out;
  for (int i = 0; i < kDecisions; ++i)
    out.push_back({filter::kDecisionNames[i], g_counts[i][0].load(), g_counts[i][1].load()});
  return out;
}

}  // namespace graze::exact
