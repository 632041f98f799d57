#include "librarian/batch/shard.h"

#include <charconv>

#include "librarian/common/error.h"

namespace librarian::batch {
namespace {

// a whole number, or -1 for text that is not one (shards are never negative)
int whole(const std::string& text) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() ? value : -1;
}

Shard checked(int index, int count, const std::string& what) {
  if (count < 1 || index < 0 || index >= count) throw InputError(what + " is not a shard K/N with 0 <= K < N");
  return {index, count};
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw InputError("--shard '" + text + "' is not K/N");
  return checked(whole(text.substr(0, slash)), whole(text.substr(slash + 1)), "--shard '" + text + "'");
}

std::optional<Shard> shard_from_environment(const std::function<const char*(const char*)>& getenv) {
  const auto value = [&](const char* name, const char* fallback) {
    const char* v = getenv(name);
    return std::string(v ? v : fallback);
  };
  if (getenv("SLURM_ARRAY_TASK_ID")) {
    const std::string id = value("SLURM_ARRAY_TASK_ID", ""), first = value("SLURM_ARRAY_TASK_MIN", "0"),
                      count = value("SLURM_ARRAY_TASK_COUNT", "unset");
    const int task = whole(id), min = whole(first);
    return checked(task >= 0 && min >= 0 ? task - min : -1, whole(count),
                   "SLURM_ARRAY_TASK_ID " + id + " (min " + first + ", count " + count + ")");
  }
  if (getenv("JOB_COMPLETION_INDEX")) {
    const std::string index = value("JOB_COMPLETION_INDEX", ""), count = value("LIBRARIAN_SHARD_COUNT", "unset");
    return checked(whole(index), whole(count),
                   "JOB_COMPLETION_INDEX " + index + " with LIBRARIAN_SHARD_COUNT " + count);
  }
  return std::nullopt;
}

}  // namespace librarian::batch
