// The splitmix64 finalizer (Steele, Lea & Flood 2014): every input bit reaches every output bit.
// Shared by the planner's hash tables (lattice_search.cc) and memos (heuristic.cc).
#pragma once

#include <cstdint>

namespace quadloop::planner {

inline std::uint64_t SplitMix64Finalize(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

}  // namespace quadloop::planner
