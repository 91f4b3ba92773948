// Random draws for campaigns, defined here bit for bit (std::normal_distribution and friends are
// implementation-defined): SplitMix64 streams keyed by (seed, run, parameter name), so a run's
// parameters depend on nothing else -- not the thread that flies it, the shard, or the other parameters.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace fcs::campaign {

// SplitMix64's output function (Steele, Lea, Flood 2014): a bijective 64-bit mix.
inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// FNV-1a, 64 bit: a fixed hash of a name or a file's text.
inline std::uint64_t fnv1a64(std::string_view text, std::uint64_t h = 0xCBF29CE484222325ull) {
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return h;
}

// One parameter's stream in one run.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::int64_t run, std::string_view name)
      : state_(mix64(mix64(mix64(seed) ^ static_cast<std::uint64_t>(run)) ^ fnv1a64(name))) {}
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform on [0, 1): the top 53 bits.
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

// Uniform on [lo, hi] (hi reached only by rounding).
double draw_uniform(RandomStream& r, double lo, double hi);
// Normal(mean, sigma) truncated to [lo, hi], by Box-Muller and rejection. Throws std::runtime_error
// after 1e6 rejections (the loader refuses bounds holding less than 1 % of the distribution).
double draw_truncated_normal(RandomStream& r, double mean, double sigma, double lo, double hi);
// An index into weights (all > 0), with probability proportional to its weight.
std::size_t draw_choice(RandomStream& r, const std::vector<double>& weights);

// Probability that Normal(mean, sigma) falls in [lo, hi].
double normal_mass(double mean, double sigma, double lo, double hi);

}  // namespace fcs::campaign
