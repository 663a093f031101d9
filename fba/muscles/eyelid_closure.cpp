#include "fba/muscles/eyelid_closure.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace fba {

EyelidMargin make_eyelid_margin(const glm::dvec3& corner_a, const glm::dvec3& corner_b, const glm::dvec3& lid_fp) {
  EyelidMargin e;
  glm::dvec3 along = corner_b - corner_a;
  along.z = 0.0;
  const double len = glm::length(along);
  if (!(len > 0.0) || !std::isfinite(len)) return e;
  e.along = along / len;
  e.half_width = 0.5 * len;
  e.centre = 0.5 * (corner_a + corner_b);
  e.across = glm::dvec3(-e.along.y, e.along.x, 0.0);
  glm::dvec3 d = lid_fp - e.centre;
  d.z = 0.0;
  double y = glm::dot(d, e.across);
  if (y < 0.0) {
    e.across = -e.across;
    y = -y;
  }
  const double s = glm::dot(d, e.along) / e.half_width;
  if (!(y > 0.0) || !(std::abs(s) < 1.0)) {
    e.half_width = 0.0;
    return e;
  }
  e.height = y / (1.0 - s * s);
  return e;
}

// Based on: Waters' sphincter falloff (Bouzid et al. eq. 2, as corrected in
// sphincter_muscle.h), normalised on a parabolic lid margin through the eye
// corners and applied across the eye: the palpebral orbicularis closes the lid
// over the eye (the margin meets its twin along the fissure) while the
// canthal tendons hold the corners.
glm::dvec3 lid_closing_displacement(const SphincterMuscle& m, const EyelidMargin& margin, const glm::dvec3& p) {
  constexpr double kHalfPi = 1.57079632679489661923;
  if (!(margin.half_width > 0.0) || !(margin.height > 0.0)) return glm::dvec3(0.0);
  const double rho = elliptic_radius(m, p);
  if (!(rho < 1.0)) return glm::dvec3(0.0);
  glm::dvec3 d = p - margin.centre;
  d.z = 0.0;
  const double y = glm::dot(d, margin.across);
  const double s = glm::dot(d, margin.along) / margin.half_width;
  if (!(y > 0.0) || !(std::abs(s) < 1.0)) return glm::dvec3(0.0);
  const double h = margin.height * (1.0 - s * s);
  double g = 1.0;
  if (y > h) {
    const double falloff = std::cos(rho * kHalfPi);
    const double rho_m = elliptic_radius(m, p - (y - h) * margin.across);
    const double at_margin = rho_m < 1.0 ? std::cos(rho_m * kHalfPi) : 0.0;
    g = at_margin > 0.0 ? std::min(1.0, falloff / at_margin) : falloff;
  }
  // Towards the other lid, and never away from EP: a vertex nearer the other
  // lid than EP is (beside a corner lying below EP's level, Song's inner
  // corners) is also drawn along the eye line towards EP, by the least share
  // lambda <= 1 of its motion that makes the pull point towards EP (cosine
  // >= kTowards in the front view); a vertex that even then would not is left.
  constexpr double kTowards = 0.05;
  glm::dvec3 e = m.epicenter - p;
  e.z = 0.0;
  const double e_len = glm::length(e), e_across = -glm::dot(e, margin.across), e_along = glm::dot(e, margin.along);
  double lambda = 0.0;
  if (e_across < kTowards * e_len) {
    if (!(std::abs(e_along) > 0.0)) return glm::dvec3(0.0);
    lambda = (kTowards * e_len - e_across) / std::abs(e_along);
    if (lambda > 1.0) return glm::dvec3(0.0);
  }
  const glm::dvec3 dir = -margin.across + (e_along < 0.0 ? -lambda : lambda) * margin.along;
  return (g * std::min(h, y)) * dir;
}

}  // namespace fba
