#include "fcs/campaign/random.hpp"

#include <cmath>
#include <stdexcept>

namespace fcs::campaign {

double draw_uniform(RandomStream& r, double lo, double hi) {
  const double v = lo + (hi - lo) * r.uniform01();
  return v > hi ? hi : v;
}

double draw_truncated_normal(RandomStream& r, double mean, double sigma, double lo, double hi) {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  for (int attempt = 0; attempt < 1000000; ++attempt) {
    // Box-Muller, one of the pair: u1 in (0, 1] keeps the logarithm finite.
    const double u1 = 1.0 - r.uniform01();
    const double u2 = r.uniform01();
    const double v = mean + sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
    if (v >= lo && v <= hi) return v;
  }
  throw std::runtime_error("truncated normal: no draw inside the bounds in 1e6 attempts");
}

std::size_t draw_choice(RandomStream& r, const std::vector<double>& weights) {
  double total = 0.0;
  for (const double w : weights) total += w;
  const double u = r.uniform01() * total;
  double cumulative = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    cumulative += weights[i];
    if (u < cumulative) return i;
  }
  return weights.size() - 1;  // u within rounding of the total
}

double normal_mass(double mean, double sigma, double lo, double hi) {
  const double a = (lo - mean) / (sigma * std::sqrt(2.0));
  const double b = (hi - mean) / (sigma * std::sqrt(2.0));
  return 0.5 * (std::erf(b) - std::erf(a));
}

}  // namespace fcs::campaign
