#pragma once
// Seed derivation: every random stream's seed is a hash of (base seed, stream or trial index), so
// results never depend on the order in which streams or trials are created (or on thread count).
#include <cstdint>

namespace quadloop::sim {

/// SplitMix64 finaliser of base ^ golden-ratio multiple of `stream`: independent-looking seeds.
inline std::uint64_t DeriveSeed(std::uint64_t base, std::uint64_t stream) {
  std::uint64_t z = base + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Stream ids of the parts of one flight.
enum SeedStream : std::uint64_t {
  kSeedWind = 1,
  kSeedLidar = 2,
  kSeedEstimate = 3,
};

}  // namespace quadloop::sim
