#include "fba/standard/fapu.h"

#include <cmath>
#include <string>
#include <vector>

namespace fba {

double Fapu::unit(FapuKind kind) const {
  switch (kind) {
    case FapuKind::kES: return es();
    case FapuKind::kIRISD: return irisd();
    case FapuKind::kENS: return ens();
    case FapuKind::kMNS: return mns();
    case FapuKind::kMW: return mw();
    case FapuKind::kAU: return kAngleUnitRad;
    case FapuKind::kNone: return 0.0;
  }
  return 0.0;
}

Status compute_fapu(const FpLookup& lookup, Fapu* out) {
  const FpId needed[] = {{3, 5}, {3, 6}, {3, 1}, {3, 3}, {9, 15}, {2, 2}, {8, 3}, {8, 4}};
  std::string missing;
  for (FpId id : needed) {
    if (!lookup(id)) missing += (missing.empty() ? "" : ", ") + to_string(id);
  }
  if (!missing.empty())
    return Status::error(Errc::kMissingFeaturePoint, "FAPU needs feature points " + missing);

  auto p = [&](FpId id) { return *lookup(id); };
  Fapu f;
  f.es0 = p({3, 5}).x - p({3, 6}).x;
  f.irisd0 = p({3, 1}).y - p({3, 3}).y;
  if (auto a = lookup({3, 2}), b = lookup({3, 4}); a && b) f.irisd0 = 0.5 * (f.irisd0 + (a->y - b->y));
  f.ens0 = p({3, 5}).y - p({9, 15}).y;
  f.mns0 = p({9, 15}).y - p({2, 2}).y;
  f.mw0 = p({8, 3}).x - p({8, 4}).x;

  struct Check {
    const char* name;
    double value;
    const char* points;
  };
  const Check checks[] = {{"ES0", f.es0, "3.5.x - 3.6.x"},     {"IRISD0", f.irisd0, "3.1.y - 3.3.y"},
                          {"ENS0", f.ens0, "3.5.y - 9.15.y"},  {"MNS0", f.mns0, "9.15.y - 2.2.y"},
                          {"MW0", f.mw0, "8.3.x - 8.4.x"}};
  for (const Check& c : checks) {
    if (!std::isfinite(c.value) || c.value <= 0)
      return Status::error(Errc::kInvalidMesh, std::string(c.name) + " = " + c.points + " = " +
                                                   std::to_string(c.value) + " is not positive");
  }
  *out = f;
  return Status::success();
}

}  // namespace fba
