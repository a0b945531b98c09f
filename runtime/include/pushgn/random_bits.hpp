// The one mapping of random bits to doubles (STYLEGUIDE.md, "Determinism"): the top 53 bits of a
// std::mt19937_64 draw times 2^-53, the same on every platform, where the standard distributions
// differ between library implementations. Every random double in pushgn comes through it.
#pragma once

#include <cstdint>

#pragma GCC visibility push(default)  // the public ABI (docs/architecture.md, "Exports")

namespace pushgn {

// The double in [0, 1) given by the top 53 of `bits`.
constexpr double unit_double(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

}  // namespace pushgn

#pragma GCC visibility pop
