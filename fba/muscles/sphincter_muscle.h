// Waters' sphincter muscle (paper §4.1 eq. 2): an ellipsoidal zone squeezed
// towards its epicentre; the displacement field of one unit of contraction.
//
// Based on: Waters 1987 / Bouzid et al. eq. 2, p' = p + r·k·(o − p), with two
// corrections (README "Muscles"):
//  - coordinates are relative to the epicentre, in the ellipse's own axes
//    (u along EP→SJ, v along EP→SN made orthogonal to u, w = u × v);
//  - the falloff uses the normalised elliptic radius including depth,
//    ρ = √((u/a)² + (v/b)² + (w/c)²), r = cos(ρ·π/2) for ρ < 1 (the printed
//    cos((1 − ρ)·π/2) peaks at the rim and jumps to zero there).
// Semi-axes: a = |SJ − EP|, b = |SN − EP|, depth c = max(√(a² − b²), b) (the
// paper's ellipsoid test uses √(a² − b²), which vanishes for a round eye).
// Zone (paper): ρ < 1.
// Split: the orbicularis oculi is split at the epicentre into an upper and a
// lower half (v < 0 / v ≥ 0 with v towards SN, i.e. towards the lower lid) so
// that FAPs 19-22 move each lid alone.
// How the muscles, zones, jaw, calibration and joint solve fit together: docs/muscles.md.
#pragma once

#include <glm/vec3.hpp>

#include "fba/muscles/muscle_table.h"

namespace fba {

struct SphincterMuscle {
  glm::dvec3 epicenter{0.0};  // EP (model units)
  glm::dvec3 u{1, 0, 0};      // unit, towards SJ
  glm::dvec3 v{0, -1, 0};     // unit, towards SN, orthogonal to u
  glm::dvec3 w{0, 0, 1};      // u × v
  double a = 0.0, b = 0.0, c = 0.0;  // semi-axes along u, v, w (model units), > 0 when valid
  double core = 0.0;          // |SJ − EP| (a = reach·core)
  double corner_power = 0.0;  // exponent of the corner weight (0: none)
  double across = 1.0;        // share of the pull across u (its v and w parts) kept (1: Waters' radial pull)
  glm::dvec3 protrusion{0.0}; // forward motion per unit of the pull along u (model space; 0: none)
};

// The largest displacement at full contraction: kFullContraction x b.
double full_contraction(const SphincterMuscle& m);

enum class SphincterHalf : unsigned char {
  kWhole,
  kUpper,  // v-coordinate < 0 (away from SN)
  kLower,  // v-coordinate >= 0 (the SN side)
};

// Degenerate input (SJ == EP, SN on the u line) gives a = 0 or b = 0: influences nothing.
// `reach` (>= 1) widens the ellipse along u: a = reach·|SJ − EP| (the mouth's
// sphincter reaches past the lip corners SJ so that they move); the depth c is
// computed from |SJ − EP| as above. `corner_power` > 0 weights the field by
// min(1, |(p − EP)·u| / |SJ − EP|)^corner_power: the pull concentrates at SJ's
// end of the axis (the lip corners) and vanishes on the midline. `across` in
// [0, 1] scales the pull's parts across u (v, w): below 1 the ring shortens
// along its width more than it squeezes across it (the mouth's purse string
// draws the corners in without flattening the lips). `protrusion` adds, per
// unit of the pull along u, that vector (the lips pushed forward as the ring
// tightens; its length is the share, e.g. 0.2 of the inward motion).
SphincterMuscle make_sphincter_muscle(const glm::dvec3& semi_major_point, const glm::dvec3& semi_minor_point,
                                      const glm::dvec3& epicenter, double reach = 1.0, double corner_power = 0.0,
                                      double across = 1.0, const glm::dvec3& protrusion = glm::dvec3(0.0));

// Normalised elliptic radius ρ of p (0 at EP, 1 on the ellipsoid).
double elliptic_radius(const SphincterMuscle& m, const glm::dvec3& p);

// ρ < 1 and p in the requested half.
bool in_zone(const SphincterMuscle& m, const glm::dvec3& p, SphincterHalf half = SphincterHalf::kWhole);

// Displacement of neutral p per unit contraction: cos(ρ·π/2)·(EP − p) (times
// the corner weight, its parts across u times `across`, plus the protrusion:
// make_sphincter_muscle), zero outside the zone or the half.
glm::dvec3 displacement(const SphincterMuscle& m, const glm::dvec3& p, SphincterHalf half = SphincterHalf::kWhole);

}  // namespace fba
