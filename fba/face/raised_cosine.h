// The raised cosine, the one smooth ramp of the library (jaw weights, field
// fades at cuts, fold-relaxation dips, region deformers): C¹, flat at both
// ends, slope at most π/2 per unit of its argument.
#pragma once

#include <algorithm>
#include <cmath>

namespace fba {

// 0 at t <= 0, 1 at t >= 1, 0.5 − 0.5·cos(π t) between (NaN stays NaN).
inline double raised_cosine_ramp(double t) {
  constexpr double kPi = 3.14159265358979323846;
  t = std::clamp(t, 0.0, 1.0);
  return 0.5 - 0.5 * std::cos(kPi * t);
}

// The falling ramp over a radius: 1 at d = 0, 0 at d >= radius (radius > 0),
// 0.5 + 0.5·cos(π d / radius) between.
inline double raised_cosine_falloff(double d, double radius) {
  constexpr double kPi = 3.14159265358979323846;
  if (d >= radius) return 0.0;
  return 0.5 + 0.5 * std::cos(kPi * d / radius);
}

}  // namespace fba
