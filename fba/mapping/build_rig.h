// Building a face's rig: every layer below put together. The muscles (31,
// orbicularis oculi split in halves) from the feature points, the face regions,
// the jaw, the head and eye joints, the skin bindings, the region deformers,
// then the calibrated FAP drives (fba/mapping/fap_mapping.h). It lives in the
// mapping layer because the calibration is its last step: fba/rig/ holds the
// representation and its evaluation and never includes this layer.
// How the muscles, zones, jaw, calibration and joint solve fit together: docs/muscles.md.
#pragma once

#include "fba/face/face.h"
#include "fba/rig/rig.h"
#include "fba/standard/status.h"

namespace fba {

// Builds the rig of a face: muscles (31, oculi split in halves), jaw, head and eye
// joints, region deformers, and the calibrated FAP drives. Errors:
// kInvalidArgument (no skin mesh), kInvalidMesh (bad triangles),
// kMissingFeaturePoint (FAPU points missing). Missing FPs of a single muscle or
// FAP are not errors: that muscle/FAP is left out and a note says why.
Status build_rig(const Face& face, const RigOptions& options, Rig* out);

}  // namespace fba
