#include "librarian/common/seed_streams.h"

#include <gtest/gtest.h>

#include <set>

namespace librarian {
namespace {

TEST(SeedStreamsTest, EachStreamOfASeedIsItsOwn) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL, 12345ULL}) {
    for (std::uint64_t stream : {streams::kWristSensor, streams::kCameraCalibration, streams::kCameraImages,
                                 streams::kOdometry, streams::kArrival}) {
      EXPECT_TRUE(seen.insert(stream_seed(seed, stream)).second) << seed << " " << stream;
      EXPECT_NE(stream_seed(seed, stream), seed);
    }
  }
  static_assert(stream_seed(1, 2) != stream_seed(2, 2));  // usable at compile time
}

TEST(SeedStreamsTest, TheWristSensorsStreamIsTheOneItAlwaysHad) {
  // one splitmix64 step over seed ^ "wrist_ft", as the simulated sensor was first seeded:
  // recorded figures keep their noise
  std::uint64_t z = 1ULL ^ 0x77726973745f6674ULL;
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  EXPECT_EQ(stream_seed(1, streams::kWristSensor), z ^ (z >> 31));
}

}  // namespace
}  // namespace librarian
