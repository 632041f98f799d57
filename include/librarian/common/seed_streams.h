#pragma once
/// @file
/// Independent random streams from one seed: each consumer of randomness (the scene
/// generator, the wrist sensor, the cameras, the odometry, the set-up) draws from its own
/// stream, so that adding draws to one leaves the others as they were.

#include <cstdint>

namespace librarian {

/// The seed of stream `stream` (a fixed tag, such as eight ASCII characters) of `seed`: one
/// splitmix64 step over seed ^ stream. Different tags give unrelated seeds.
constexpr std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed ^ stream;
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// The streams' tags.
namespace streams {
inline constexpr std::uint64_t kWristSensor = 0x77726973745f6674ULL;        // "wrist_ft"
inline constexpr std::uint64_t kCameraCalibration = 0x63616d5f63616c69ULL;  // "cam_cali"
inline constexpr std::uint64_t kCameraImages = 0x63616d5f696d6167ULL;       // "cam_imag"
inline constexpr std::uint64_t kOdometry = 0x6f646f6d65747279ULL;           // "odometry"
inline constexpr std::uint64_t kArrival = 0x6172726976616c5fULL;            // "arrival_"
inline constexpr std::uint64_t kBenchmarkDraw = 0x62656e63685f6472ULL;      // "bench_dr"
inline constexpr std::uint64_t kLaser = 0x6c617365725f7363ULL;              // "laser_sc"
inline constexpr std::uint64_t kFetchRequests = 0x66657463685f7271ULL;      // "fetch_rq"
inline constexpr std::uint64_t kFetchStale = 0x66657463685f7374ULL;         // "fetch_st"
inline constexpr std::uint64_t kLabelStyle = 0x6c6162656c5f7374ULL;         // "label_st"
}  // namespace streams

}  // namespace librarian
