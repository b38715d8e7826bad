// campaign/shard.cpp — --shard i/N and --shard auto (campaign/shard.hpp).
#include "campaign/shard.hpp"

#include <cstdint>
#include <sstream>
#include <stdexcept>

namespace graze {

namespace {

// A variable's value as a number in [0, 2^32), or an error naming it.
std::optional<std::uint64_t> number(const std::function<const char*(const char*)>& getenv, const char* name,
                                    bool required) {
  const char* v = getenv(name);
  if (!v) {
    if (required) throw std::invalid_argument(std::string(name) + " is not set");
    return std::nullopt;
  }
  const std::string s = v;
  if (s.empty() || s.size() > 10 || s.find_first_not_of("0123456789") != std::string::npos ||
      std::stoull(s) > 0xffffffffull)
    throw std::invalid_argument(std::string(name) + "='" + s + "' is not a number");
  return std::stoull(s);
}

}  // namespace

ShardChoice choose_shard(const std::string& spec, std::optional<unsigned> shards,
                         const std::function<const char*(const char*)>& getenv) {
  ShardChoice c;
  if (spec != "auto") {
    unsigned i = 0, n = 0;
    char slash = 0;
    std::istringstream in(spec);
    if (!(in >> i >> slash >> n) || slash != '/' || n == 0 || i >= n || !in.eof())
      throw std::invalid_argument("--shard wants i/N with 0 <= i < N, or auto; got '" + spec + "'");
    if (shards && *shards != n)
      throw std::invalid_argument("--shards " + std::to_string(*shards) + " disagrees with --shard " + spec);
    c.index = i;
    c.count = n;
    c.source = "--shard";
    return c;
  }
  const bool slurm = getenv("SLURM_ARRAY_TASK_ID") != nullptr;
  const bool k8s = getenv("JOB_COMPLETION_INDEX") != nullptr;
  if (slurm && k8s)
    throw std::invalid_argument(
        "--shard auto: both SLURM_ARRAY_TASK_ID and JOB_COMPLETION_INDEX are set; give --shard i/N");
  std::uint64_t index = 0, count = 0;
  if (slurm) {
    const auto id = *number(getenv, "SLURM_ARRAY_TASK_ID", true);
    const auto min = *number(getenv, "SLURM_ARRAY_TASK_MIN", true);
    const auto max = *number(getenv, "SLURM_ARRAY_TASK_MAX", true);
    count = *number(getenv, "SLURM_ARRAY_TASK_COUNT", true);
    const auto step = number(getenv, "SLURM_ARRAY_TASK_STEP", false).value_or(1);
    const std::string vars = "SLURM_ARRAY_TASK_ID=" + std::to_string(id) + ", _MIN=" + std::to_string(min) +
                             ", _MAX=" + std::to_string(max) + ", _STEP=" + std::to_string(step) +
                             ", _COUNT=" + std::to_string(count);
    if (step == 0 || count == 0 || max < min || min + (count - 1) * step != max)
      throw std::invalid_argument("--shard auto: the job array is not a regular range (" + vars +
                                  "): submit it as --array=0-" + std::string(count ? std::to_string(count - 1) : "N-1") +
                                  " (a % limit is fine)");
    if (id < min || (id - min) % step != 0 || (id - min) / step >= count)
      throw std::invalid_argument("--shard auto: the task is outside its array (" + vars + ")");
    index = (id - min) / step;
    c.source = "Slurm job array";
  } else if (k8s) {
    index = *number(getenv, "JOB_COMPLETION_INDEX", true);
    const auto env_count = number(getenv, "GRAZE_SHARDS", false);
    if (!shards && !env_count)
      throw std::invalid_argument(
          "--shard auto: JOB_COMPLETION_INDEX is set (a Kubernetes Indexed Job) but not the count: give --shards N "
          "or set GRAZE_SHARDS to the Job's completions");
    if (shards && env_count && *shards != *env_count)
      throw std::invalid_argument("--shard auto: --shards " + std::to_string(*shards) + " disagrees with GRAZE_SHARDS=" +
                                  std::to_string(*env_count));
    count = shards ? *shards : *env_count;
    if (count == 0 || index >= count)
      throw std::invalid_argument("--shard auto: JOB_COMPLETION_INDEX=" + std::to_string(index) +
                                  " is outside the count " + std::to_string(count));
    c.source = "Kubernetes Indexed Job";
  } else {
    throw std::invalid_argument(
        "--shard auto: no scheduler's variables are set (a Slurm job array sets SLURM_ARRAY_TASK_ID, _MIN, _MAX, "
        "_COUNT; a Kubernetes Indexed Job sets JOB_COMPLETION_INDEX, with GRAZE_SHARDS or --shards N for the count)");
  }
  if (shards && *shards != count)
    throw std::invalid_argument("--shard auto: --shards " + std::to_string(*shards) + " disagrees with the " +
                                c.source + "'s " + std::to_string(count) + " tasks");
  c.index = static_cast<unsigned>(index);
  c.count = static_cast<unsigned>(count);
  return c;
}

}  // namespace graze
