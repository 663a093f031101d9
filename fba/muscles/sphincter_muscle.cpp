#include "fba/muscles/sphincter_muscle.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace fba {
namespace {
constexpr double kHalfPi = 1.57079632679489661923;
}

// Based on: Bouzid et al. Table 2 / eq. 2 with the corrections in the header:
// the ellipse's own frame (Gram-Schmidt of EP->SJ, EP->SN) so the formula holds
// for any orientation of the face, and a depth semi-axis that never vanishes.
// The reach and the corner weight (the mouth's sphincter, whose printed SJ is
// the lip corner, on the rim, where the falloff is 0): Waters' field with the
// ellipse widened along u, times (|u-coordinate| / |SJ − EP|)^corner_power, so
// that the pull concentrates at the modiolus, where the fibres of orbicularis
// oris converge (the modiolus of the anatomy texts).
SphincterMuscle make_sphincter_muscle(const glm::dvec3& semi_major_point, const glm::dvec3& semi_minor_point,
                                      const glm::dvec3& epicenter, double reach, double corner_power,
                                      double across, const glm::dvec3& protrusion) {
  SphincterMuscle m;
  m.epicenter = epicenter;
  const glm::dvec3 du = semi_major_point - epicenter;
  const double a = glm::length(du);
  if (!(a > 0.0) || !std::isfinite(a)) return m;
  m.u = du / a;
  glm::dvec3 dv = semi_minor_point - epicenter;
  dv -= glm::dot(dv, m.u) * m.u;
  const double b = glm::length(dv);
  if (!(b > 0.0) || !std::isfinite(b)) return m;
  m.v = dv / b;
  m.w = glm::cross(m.u, m.v);
  m.a = reach * a;
  m.core = a;
  m.corner_power = corner_power;
  m.across = std::clamp(across, 0.0, 1.0);
  m.protrusion = protrusion;
  m.b = b;
  m.c = std::max(std::sqrt(std::max(a * a - b * b, 0.0)), b);
  return m;
}

double elliptic_radius(const SphincterMuscle& m, const glm::dvec3& p) {
  if (!(m.a > 0.0 && m.b > 0.0)) return INFINITY;
  const glm::dvec3 d = p - m.epicenter;
  const double u = glm::dot(d, m.u) / m.a;
  const double v = glm::dot(d, m.v) / m.b;
  const double w = glm::dot(d, m.w) / m.c;
  return std::sqrt(u * u + v * v + w * w);
}

bool in_zone(const SphincterMuscle& m, const glm::dvec3& p, SphincterHalf half) {
  if (!(elliptic_radius(m, p) < 1.0)) return false;
  if (half == SphincterHalf::kWhole) return true;
  const bool lower = glm::dot(p - m.epicenter, m.v) >= 0.0;
  return half == SphincterHalf::kLower ? lower : !lower;
}

glm::dvec3 displacement(const SphincterMuscle& m, const glm::dvec3& p, SphincterHalf half) {
  if (!in_zone(m, p, half)) return glm::dvec3(0.0);
  const double rho = elliptic_radius(m, p);
  double along = 1.0;
  if (m.corner_power > 0.0) {
    const double t = std::min(1.0, std::abs(glm::dot(p - m.epicenter, m.u)) / m.core);
    along = std::pow(t, m.corner_power);
  }
  const glm::dvec3 pull = m.epicenter - p;
  const double along_u = glm::dot(pull, m.u);
  const glm::dvec3 shaped = along_u * m.u + m.across * (pull - along_u * m.u) + std::abs(along_u) * m.protrusion;
  return along * std::cos(rho * kHalfPi) * shaped;
}

double full_contraction(const SphincterMuscle& m) { return kFullContraction * m.b; }

}  // namespace fba
