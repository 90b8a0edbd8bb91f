#pragma once
/// @file prng.hpp
/// The campaign's random numbers: splitmix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014; the constants of Vigna's reference implementation) and an explicit mapping from 64 bits to doubles.
/// Standard-library distributions are implementation-defined (std::uniform_real_distribution differs between
/// libstdc++, libc++ and MSVC), so a seed gives the same scenarios on every platform only with a mapping of our own:
/// the top 53 bits scaled by 2^-53 are exact in IEEE binary64, and a + (b - a) u is one rounded multiply and add
/// (the project builds with -ffp-contract=off, so never a fused one).
#include <cstdint>

namespace wbl::campaign {

class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}

  constexpr std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// [0, 1): the top 53 bits times 2^-53.
  constexpr double unit() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// [lo, hi).
  constexpr double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * unit(); }
  /// An integer in [lo, hi] (modulo reduction: the bias is below 2^-60 for the small ranges used here).
  constexpr int integer(int lo, int hi) noexcept {
    const auto span = static_cast<std::uint64_t>(hi - lo) + 1u;
    return lo + static_cast<int>(next() % span);
  }

 private:
  std::uint64_t state_;
};

/// The stream of case `index` of a campaign: independent of how many cases the campaign has and of the other
/// cases, so case 7 of `--n 10` is case 7 of `--n 60`.
[[nodiscard]] constexpr SplitMix64 case_stream(std::uint64_t seed, int index) noexcept {
  SplitMix64 mix(seed ^ (0xD1B54A32D192ED03ull * (static_cast<std::uint64_t>(index) + 1u)));
  return SplitMix64(mix.next());
}

}  // namespace wbl::campaign
