// Plausibility check of a loaded face: data integrity (finite positions,
// indices in range), mesh defects, FAPU, and the MPEG-4 frame (left FPs on
// +X, eyes above the nose, mouth below it, chin below the mouth, nose in front).
//
// Errors name the point or mesh and say what is wrong, e.g.
//   "feature point 3.5 (left eye pupil) is at x = -3.1, right of 3.6 at x = 3.1:
//    the face is mirrored or looks along -Z"
//   "mesh 'skin': vertex 17 is not finite"
//   "mesh 'skin': 14 of 898 triangles are degenerate (first: 3)"   (warning)
#pragma once

#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/fapu.h"
#include "fba/standard/status.h"

namespace fba {

struct FaceCheckOptions {
  bool require_fapu = true;  // missing FAPU points are an error (else a warning)
};

struct FaceReport {
  bool has_fapu = false;
  Fapu fapu;                          // valid when has_fapu
  std::vector<std::string> warnings;  // non-fatal findings, each a full sentence with the location
};

// Checks `face`. Fails with the first fatal problem:
// - kInvalidMesh: no mesh, no skin mesh, empty skin, a non-finite position, a
//   triangle/uv/normal/texture index out of range, a skin mesh whose
//   triangles are all degenerate, non-manifold edges (> 2 faces) in the skin;
// - kOutOfRange: a feature point whose mesh/vertex index is out of range or
//   whose position is not finite;
// - kMissingFeaturePoint: (require_fapu) the FPs of a FAPU are missing;
// - kInvalidMesh: a FAPU distance <= 0, or a left/right, above/below,
//   front/back relation contradicting the MPEG-4 frame (naming both points).
// Warnings: degenerate triangles, bow-tie vertices, inconsistent winding,
// FAPU ratios outside human proportions (ES0/MW0 outside 0.9..2.2, ENS0/MNS0
// outside 1.0..4.0), FPs off the midline by more than 5% of ES0 (centre points).
Status check_face(const Face& face, const FaceCheckOptions& options, FaceReport* report);

}  // namespace fba
