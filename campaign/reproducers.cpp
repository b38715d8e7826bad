// campaign/reproducers.cpp — failure modes' reproducers (campaign/reproducers.hpp).
#include "campaign/reproducers.hpp"

#include <map>
#include <ostream>
#include <vector>

#include "campaign/store.hpp"
#include "gen/search.hpp"
#include "src/case.hpp"
#include "src/reasons.hpp"
#include "src/routines.hpp"

namespace graze {

std::optional<FailureModeKey> failure_mode_of(const std::string& routine, const std::string& reason) {
  if (reason == kErrorReason) return std::nullopt;
  const auto a = routine.find('/'), b = routine.rfind('/');
  if (a == std::string::npos || b == a) return std::nullopt;
  const std::string variant = routine.substr(a + 1, b - a - 1);
  if (variant.find('@') != std::string::npos) return std::nullopt;
  return FailureModeKey{routine.substr(0, a), variant, reason};
}

bool simpler_example(const nlohmann::json& a, const nlohmann::json& b) { return dump_json(a).size() < dump_json(b).size(); }

namespace {

// A case of thousands of numbers (a modelled mesh) is kept as found: each
// shrink step judges it whole (the elephant's 5 558 triangles, once its
// scaling move had made the mesh no longer the file's own, took minutes).
constexpr std::size_t kLargestShrunk = 3000;

}  // namespace

ShrinkTally shrink_reproducers(Store& store, std::ostream& log) {
  ShrinkTally tally;
  std::map<FailureModeKey, Finding> example;
  for (auto& f : store.findings()) {
    const auto k = failure_mode_of(f.routine, f.reason);
    if (!k) continue;
    auto it = example.find(*k);
    if (it == example.end()) example.emplace(*k, std::move(f));
    else if (simpler_example(f.case_json, it->second.case_json)) it->second = std::move(f);
  }
  tally.modes = example.size();
  const auto done = store.reproducers();
  for (const auto& [key, f] : example) {
    const std::string id = finding_signature(f);
    if (done.count(id)) {
      ++tally.kept;
      continue;
    }
    const Routine* r = find_routine(f.routine);
    if (!r) {
      ++tally.skipped;
      continue;
    }
    StoredReproducer out{f.case_json, false};
    auto p = parse_case_json(f.case_json);
    if (!p.c) {
      log << "graze shrink: finding " << id << " (" << f.routine << "): its case does not read: " << p.error << '\n';
      continue;
    }
    const bool unshrinkable = f.reason.rfind("crash", 0) == 0 || f.reason == "timeout" || f.reason == "fpenv" ||
                              p.c->family->geometry(*p.c).size() > kLargestShrunk;
    if (!unshrinkable) {
      try {
        const auto s = gen::shrink(*p.c, *r);
        if (s.failed_initially && s.after < s.before) {
          out.case_json = to_json(s.shrunk);
          out.shrunk = true;
        }
      } catch (const std::exception& e) {
        log << "graze shrink: finding " << id << " (" << f.routine << "): " << e.what() << " (kept as found)\n";
      }
    }
    store.put_reproducer(id, out);
    ++(out.shrunk ? tally.shrunk : tally.as_found);
  }
  return tally;
}

}  // namespace graze
