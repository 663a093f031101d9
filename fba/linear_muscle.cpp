#include "fba/linear_muscle.h"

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
// so the cone just contains RP, clamped to [20°, 60°] so that collinear key
// points still give a usable cone and none becomes a half-space.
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

// Based on: Bouzid et al. eq. 1 with the corrected radial term (header), and
// Waters 1987's unit pull direction towards v1.
glm::dvec3 displacement(const LinearMuscle& m, const glm::dvec3& p) {
  if (!in_zone(m, p)) return glm::dvec3(0.0);
  const glm::dvec3 d = p - m.attachment;
  const double dist = glm::length(d);
  const glm::dvec3 fibre = m.insertion - m.attachment;
  const double cos_beta = glm::dot(d, fibre) / (dist * glm::length(fibre));
  const double cos_alpha = std::cos(m.alpha);
  const double a = (cos_beta - cos_alpha) / (1.0 - cos_alpha);
  double r;
  if (dist < m.rs)
    r = std::cos((1.0 - dist / m.rs) * kHalfPi);
  else
    r = std::cos((dist - m.rs) / (m.rf - m.rs) * kHalfPi);
  return (a * r) * (-d / dist);
}

}  // namespace fba
