// FAPU: the Facial Animation Parameter Units of a neutral face.
//
// Based on: shared/spec/mpeg4-fba.md §2 (ISO/IEC 14496-2 FAPU definitions):
//   ES0 = 3.5.x - 3.6.x, IRISD0 = 3.1.y - 3.3.y, ENS0 = 3.5.y - 9.15.y,
//   MNS0 = 9.15.y - 2.2.y, MW0 = 8.3.x - 8.4.x, unit = distance0 / 1024, AU = 1e-5 rad.
// Distances are in model units (whatever the mesh uses, e.g. cm for MediaPipe).
#pragma once

#include <functional>
#include <optional>

#include <glm/vec3.hpp>

#include "fba/standard/fap_table.h"
#include "fba/standard/feature_points.h"
#include "fba/standard/status.h"

namespace fba {

constexpr double kAngleUnitRad = 1e-5;  // AU
constexpr double kFapuDivisor = 1024.0;

struct Fapu {
  // Neutral-face distances, model units.
  double es0 = 0, irisd0 = 0, ens0 = 0, mns0 = 0, mw0 = 0;

  double es() const { return es0 / kFapuDivisor; }
  double irisd() const { return irisd0 / kFapuDivisor; }
  double ens() const { return ens0 / kFapuDivisor; }
  double mns() const { return mns0 / kFapuDivisor; }
  double mw() const { return mw0 / kFapuDivisor; }

  // Size of one unit of `kind`: model units for distances, radians for kAU, 0 for kNone.
  double unit(FapuKind kind) const;
};

// Looks up the neutral position of a feature point; nullopt when the face lacks it.
using FpLookup = std::function<std::optional<glm::dvec3>(FpId)>;

// Computes the FAPU from feature-point positions. IRISD0 averages both eyes
// when 3.2/3.4 are present too. Errors: kMissingFeaturePoint naming every
// missing point ("FAPU needs feature points 3.5, 9.15"), kInvalidMesh when a
// distance is not positive (naming the FAPU and its points).
Status compute_fapu(const FpLookup& lookup, Fapu* out);

}  // namespace fba
