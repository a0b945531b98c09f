// SplitMix64's output function: a fixed 64-bit mixing hash shared by the split and the generator's seeding.
#pragma once

#include <cstdint>

namespace pushgn::data {

// Mixes x into a well-distributed 64-bit value (Steele, Lea & Flood 2014); fixed forever.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace pushgn::data
