// exact/filter.cpp — the filters' process-wide decision counters.
#include "exact/filter.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

namespace graze::exact {

namespace {
constexpr int kDecisions = filter::kMaxDecisions;
// Each thread counts in its own block (a plain load and store, no shared
// cache line: one atomic add per decision on a shared counter made the two
// workers trade its line several times a case); the blocks of live threads
// are summed when read, and a thread's block is added to the retired
// totals when it ends. The counts are atomics so that a reader on another
// thread sees whole values.
struct Block {
  std::atomic<unsigned long long> c[kDecisions][2] = {};
};
std::mutex g_mutex;
std::vector<const Block*> g_live;
unsigned long long g_retired[kDecisions][2] = {};

struct Local {
  Block block;
  Local() {
    std::lock_guard<std::mutex> lock(g_mutex);
    g_live.push_back(&block);
  }
  ~Local() {
    std::lock_guard<std::mutex> lock(g_mutex);
    for (int i = 0; i < kDecisions; ++i)
      for (int k = 0; k < 2; ++k) g_retired[i][k] += block.c[i][k].load(std::memory_order_relaxed);
    g_live.erase(std::find(g_live.begin(), g_live.end(), &block));
  }
};
Block& local_block() {
  thread_local Local local;
  return local.block;
}
}  // namespace

namespace filter {
namespace {
// The registered names, written while the program starts (each family's
// decisions are namespace-scope objects) and read afterwards.
struct Names {
  std::mutex mutex;
  const char* name[kMaxDecisions] = {};
  std::atomic<int> n{0};
};
Names& names() {
  static Names r;
  return r;
}
}  // namespace

Decision::Decision(const char* name) {
  auto& r = names();
  std::lock_guard<std::mutex> lock(r.mutex);
  const int n = r.n.load();
  for (int i = 0; i < n; ++i)
    if (std::strcmp(r.name[i], name) == 0) {
      id_ = i;
      return;
    }
  if (n == kMaxDecisions) {  // a build's mistake, before main: said, not a wrong count
    std::fprintf(stderr, "graze: more than %d filter decisions registered (exact/filter/decisions.hpp)\n", kMaxDecisions);
    std::abort();
  }
  r.name[n] = name;
  id_ = n;
  r.n.store(n + 1);
}

const char* decision_name(int id) { return names().name[id]; }
int decisions_registered() { return names().n.load(); }

void count(const Decision& d, bool filtered, unsigned long long n) {
  auto& c = local_block().c[d.id()][filtered ? 0 : 1];
  c.store(c.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);  // this thread alone writes it
}
}  // namespace filter

std::string_view to_string(Method m) {
  switch (m) {
    case Method::integer: return "integer";
    case Method::reference: return "reference";
    case Method::filtered: return "filtered";
  }
  return "?";
}

std::vector<DecisionCount> decision_counts() {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::vector<DecisionCount> out;
  for (int i = 0; i < filter::decisions_registered(); ++i) {
    unsigned long long n[2] = {g_retired[i][0], g_retired[i][1]};
    for (const Block* b : g_live)
      for (int k = 0; k < 2; ++k) n[k] += b->c[i][k].load(std::memory_order_relaxed);
    out.push_back({filter::decision_name(i), n[0], n[1]});
  }
  return out;
}

}  // namespace graze::exact
