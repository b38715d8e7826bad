// campaign/replay.hpp — graze replay: one case, every routine's answer beside the
// exact one, and the intermediate quantities (exact and in each type) where
// the bits go.
#pragma once

#include <iosfwd>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/case.hpp"
#include "src/routines.hpp"

namespace graze {

nlohmann::json replay(const Case& c, const std::vector<const Routine*>& routines);
void print_replay(const nlohmann::json& r, std::ostream& out);

}  // namespace graze
