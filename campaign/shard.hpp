// campaign/shard.hpp — which shard of a campaign this process runs: `--shard i/N`
// given, or `--shard auto` from a scheduler's environment.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace graze {

struct ShardChoice {
  unsigned index = 0, count = 1;
  std::string source;  // "--shard", "Slurm job array", "Kubernetes Indexed Job"
};

// How many of a campaign's `count` case indices fall to shard i of n (the
// indices ≡ i mod n), and in how many chunks of `chunk` cases they run.
inline std::uint64_t shard_positions(std::uint64_t count, std::uint64_t i, std::uint64_t n) {
  return count > i ? (count - i + n - 1) / n : 0;
}
inline std::uint64_t chunks_of(std::uint64_t positions, std::uint64_t chunk) { return (positions + chunk - 1) / chunk; }

// `spec` is "i/N" or "auto". For auto:
//  - a Slurm job array: index (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN) /
//    SLURM_ARRAY_TASK_STEP (step 1 when unset), count SLURM_ARRAY_TASK_COUNT,
//    the array a regular range (MIN + (COUNT − 1)·STEP = MAX);
//  - a Kubernetes Indexed Job: index JOB_COMPLETION_INDEX, count `shards`
//    (--shards N) or GRAZE_SHARDS (the manifest sets it to .spec.completions).
// `shards`, when given, must agree with the scheduler's count. Anything
// else is an error naming the variables and their values: none set, both
// schedulers' set, a value that is not a number, an index outside the count.
// `getenv` is the environment (a function, so that tests can give one).
ShardChoice choose_shard(const std::string& spec, std::optional<unsigned> shards,
                         const std::function<const char*(const char*)>& getenv);

}  // namespace graze
