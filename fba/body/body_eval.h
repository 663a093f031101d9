// Body evaluation (`fbaplayer eval --body BODY`): does each BAP, alone at +-a
// quarter turn, rotate its joint about the convention's axis by the amount the
// value says — measured on the posed body, not read back from the table — and
// do left/right twins give mirror-image poses?
//
// Measurement: for the body joint J that takes BAP n, the points that move
// rigidly with J (J's and its descendants' centres, and skin vertices weighted
// only to J's subtree) are posed; the rotation axis is the normalised cross
// product of the two most independent point displacements, the angle the
// signed turn of a point about it; the measured rotation vector (axis * angle)
// must equal documented axis * value * unit within 1e-3 rad.
// Mirror twins: left BAP at +0.6 rad, right twin at +0.6 rad (X axis) or -0.6
// (Y, Z axes); every joint's posed centre must be the mirror image (x -> -x) of
// its twin's within 1 mm (meaningful for a left/right symmetric body).
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "fba/body/bap_semantics.h"
#include "fba/body/body.h"
#include "fba/standard/status.h"

namespace fba {

struct BapEvalRow {
  int bap = 0;
  int joint = -1;           // body joint that takes the BAP
  int value = 0;            // BAP units used (+- a quarter turn)
  glm::dvec3 expected{0.0};  // rotation vector, radians
  glm::dvec3 measured{0.0};
  bool ok = false;
};

struct MirrorEvalRow {
  int left = 0, right = 0;  // BAP numbers
  double error = 0.0;       // metres, largest joint mismatch
  bool ok = false;
};

struct BodyEval {
  std::vector<BapEvalRow> rows;       // every rotation BAP of the convention and extension BAP of the body, + and - value
  std::vector<MirrorEvalRow> mirror;  // every left rotation BAP with a right twin
  std::vector<int> missing;           // H-Anim joints with BAPs that the body lacks
};

// Errors: those of BodyRig::init.
Status evaluate_body(const Body& body, BapConvention convention, BodyEval* out);

}  // namespace fba
