#include "librarian/batch/shard.h"

#include <gtest/gtest.h>

#include <map>

#include "librarian/common/error.h"

namespace librarian::batch {
namespace {

TEST(ShardTest, SlicesAreDisjointAndCoverEveryEpisode) {
  const Shard a = parse_shard("0/3"), b = parse_shard("1/3"), c = parse_shard("2/3");
  for (int e = 0; e < 20; ++e) EXPECT_EQ(a.owns(e) + b.owns(e) + c.owns(e), 1) << e;
  EXPECT_EQ(b.text(), "1/3");
  for (const char* bad : {"3/3", "-1/2", "1", "a/2", "1/0", "1/2x"}) EXPECT_THROW(parse_shard(bad), InputError) << bad;
}

// an environment of these variables alone
auto environment(std::map<std::string, std::string> vars) {
  return [vars = std::move(vars)](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
}

TEST(ShardTest, SlurmArraysAndKubernetesIndexedJobsSayWhichShard) {
  const auto slurm = shard_from_environment(
      environment({{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_MIN", "4"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  ASSERT_TRUE(slurm);
  EXPECT_EQ(slurm->index, 1);
  EXPECT_EQ(slurm->count, 4);
  const auto k8s = shard_from_environment(environment({{"JOB_COMPLETION_INDEX", "2"}, {"LIBRARIAN_SHARD_COUNT", "3"}}));
  ASSERT_TRUE(k8s);
  EXPECT_EQ(k8s->text(), "2/3");
  EXPECT_FALSE(shard_from_environment(environment({})));
  EXPECT_THROW(shard_from_environment(environment({{"SLURM_ARRAY_TASK_ID", "2"}})), InputError);  // no count
  EXPECT_THROW(shard_from_environment(environment({{"JOB_COMPLETION_INDEX", "3"}, {"LIBRARIAN_SHARD_COUNT", "3"}})),
               InputError);
}

}  // namespace
}  // namespace librarian::batch
