#include "fba/muscles/linear_muscle.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace fba {
namespace {
constexpr double kHalfPi = 1.57079632679489661923;
}

// Based on: the parameter rule stated in linear_muscle.h. Rs = L puts the peak of
// r at the insertion point, as in Waters' figure; Rf = 1.35 L lets the pull fade
// past the insertion (the prototype's value), and Rf >= 1.1 |RP - AP| keeps RP
// inside the zone (the reference point exists to delimit the moved part of the
// mesh, §4.2); the cone half-angle is the angle under which RP is seen from AP,
// so the cone contains RP, clamped to [60°, 75°]. Derivation of the lower
// bound: in spherical coordinates about AP the field k·a·r pulls radially, so
// its gradient has the shear h = k·r·|da/dβ|/d (radial change across the cone)
// besides radial and angular compression; a triangle whose normal lies at 45°
// between the radial and the angular direction folds once h exceeds about
// 2 − (compression). With full contraction k·max|D| = ¼L, r/d <= π/(2L) and
// |da/dβ| <= π/(2α): h <= ¼·(π/2)²/α = 0.62/α, 1.8 at the old 20° (the
// prototype's narrow cones folded the skin), 1.0 at 35°, 0.59 at 60°. The
// measured recognition (README) improves up to 60° because the meshes do not
// resolve the field: a cone a few edges wide leaves too few vertices for the
// skin to stretch over; 75° keeps every zone in front of AP.
LinearMuscle make_linear_muscle(const glm::dvec3& attachment, const glm::dvec3& insertion,
                                const glm::dvec3& reference) {
  LinearMuscle m;
  m.attachment = attachment;
  m.insertion = insertion;
  m.reference = reference;
  const glm::dvec3 fibre = insertion - attachment;
  const double len = glm::length(fibre);
  if (!(len > 0.0) || !std::isfinite(len)) return m;  // rs = rf = 0: inert
  const glm::dvec3 to_ref = reference - attachment;
  const double ref_len = glm::length(to_ref);
  m.rs = len;
  m.rf = std::max(1.35 * len, 1.1 * ref_len);
  double angle = kMinConeAngleRad;
  if (ref_len > 0.0) {
    const double c = std::clamp(glm::dot(fibre, to_ref) / (len * ref_len), -1.0, 1.0);
    angle = std::acos(c);
  }
  m.alpha = std::clamp(angle, kMinConeAngleRad, kMaxConeAngleRad);
  return m;
}

bool in_zone(const LinearMuscle& m, const glm::dvec3& p) {
  if (!(m.rs > 0.0)) return false;
  const glm::dvec3 d = p - m.attachment;
  const double dist = glm::length(d);
  if (!(dist > 0.0) || dist > m.rf) return false;
  const glm::dvec3 fibre = m.insertion - m.attachment;
  const double cos_beta = glm::dot(d, fibre) / (dist * glm::length(fibre));
  return cos_beta >= std::cos(m.alpha);
}

// Based on: Waters 1987's published angular falloff a = cos(β/α · π/2) and
// unit pull direction towards v1, with Bouzid et al.'s radial term corrected
// (header). The paper's a = (cos β − cos α)/(1 − cos α) has slope cot(α/2) ≈ 2/α
// at the cone's edge; Waters' cosine has at most π/(2α), 20% less shear there.
glm::dvec3 displacement(const LinearMuscle& m, const glm::dvec3& p) {
  if (!in_zone(m, p)) return glm::dvec3(0.0);
  const glm::dvec3 d = p - m.attachment;
  const double dist = glm::length(d);
  const glm::dvec3 fibre = m.insertion - m.attachment;
  const double cos_beta = glm::dot(d, fibre) / (dist * glm::length(fibre));
  const double beta = std::acos(std::clamp(cos_beta, -1.0, 1.0));
  const double a = std::cos(std::min(beta / m.alpha, 1.0) * kHalfPi);
  double r;
  if (dist < m.rs)
    r = std::cos((1.0 - dist / m.rs) * kHalfPi);
  else
    r = std::cos((dist - m.rs) / (m.rf - m.rs) * kHalfPi);
  return (a * r) * (-d / dist);
}

double full_contraction(const LinearMuscle& m) { return kFullContraction * glm::length(m.insertion - m.attachment); }

}  // namespace fba
