// Waters' linear muscle with the paper's reference point: the displacement field
// of one unit of contraction.
//
// Based on: Waters 1987 (vector muscle: cone of influence from the attachment
// v1 = AP towards the insertion IP, angular falloff a, radial falloff r, pull
// towards v1; we use Waters' published angular falloff a = cos(β/α · π/2), which
// shears the skin less at the cone's edge than the paper's
// a = (cos β − cos α)/(1 − cos α)); Bouzid et al. §4.1 eq. 1 with the radial
// term corrected to
//   r = cos((1 − d/Rs)·π/2) for d < Rs,  r = cos((d − Rs)/(Rf − Rs)·π/2) for Rs ≤ d ≤ Rf
// (d = |p − AP|; the paper prints (1 − d)/Rs), so r = 0 at AP, 1 at d = Rs, 0 at Rf.
// The pull direction is the unit vector towards AP (Waters' published form).
// Zone conditions (§4.2): 0 < d ≤ Rf and cos β ≥ cos α.
//
// Parameter rule (make_linear_muscle), L = |IP − AP|, D = |RP − AP|:
//   Rs = L                      (full effect at the insertion point)
//   Rf = max(1.35·L, 1.1·D)     (the zone reaches past IP and at least to RP: the
//                                cheek muscles' AP lies far off the face)
//   α  = clamp(∠(IP − AP, RP − AP), 60°, 75°)   (the cone contains RP; at least
//                                60° so the skin does not fold, see linear_muscle.cpp)
// Units: model units; angles in radians.
// How the muscles, zones, jaw, calibration and joint solve fit together: docs/muscles.md.
#pragma once

#include <glm/vec3.hpp>

#include "fba/muscles/muscle_table.h"

namespace fba {

struct LinearMuscle {
  glm::dvec3 attachment{0.0};  // AP = v1, the fixed end (model units)
  glm::dvec3 insertion{0.0};   // IP, in the skin
  glm::dvec3 reference{0.0};   // RP, sets the cone angle and the reach
  double rs = 0.0;             // radius of full effect (model units)
  double rf = 0.0;             // radius of zero effect, rf > rs > 0
  double alpha = 0.0;          // cone half-angle, radians, in (0, π/2)
};

// The largest displacement at full contraction: kFullContraction x |insertion − attachment|.
double full_contraction(const LinearMuscle& m);

constexpr double kMinConeAngleRad = 60.0 * 3.14159265358979323846 / 180.0;
constexpr double kMaxConeAngleRad = 75.0 * 3.14159265358979323846 / 180.0;

// Applies the parameter rule above. Degenerate key points (AP == IP) give a
// muscle with rs = rf = 0 that influences nothing (check rs > 0).
LinearMuscle make_linear_muscle(const glm::dvec3& attachment, const glm::dvec3& insertion,
                                const glm::dvec3& reference);

// The paper's zone conditions: 0 < |p − AP| ≤ Rf and cos β ≥ cos α.
bool in_zone(const LinearMuscle& m, const glm::dvec3& p);

// Displacement of neutral point p per unit contraction: a·r·unit(AP − p) (model
// units per unit of k, at most 1). Zero outside the zone.
glm::dvec3 displacement(const LinearMuscle& m, const glm::dvec3& p);

}  // namespace fba
