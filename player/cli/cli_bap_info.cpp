// The BAP table of `fbaplayer info` (.bap and .fba): per BAP used, its name,
// H-Anim joint and axis (visage convention, fba/body/bap_semantics.h) and its
// range in degrees (rotations) or millimetres (181-183) at the stream's units;
// then the joints that move (some value other than 0) with their degrees of
// freedom; then the extension BAPs the stream sets, with their raw ranges.
#include <cstdio>
#include <map>
#include <string>

#include "fba/body/bap_semantics.h"
#include "fba/body/hanim.h"
#include "player/cli/cli.h"

namespace fba::player {

void print_bap_ranges(const std::vector<BapRange>& ranges, const BapUnits& units) {
  const double deg_per_unit = units.radians_per_unit * 57.29577951308232, mm_per_unit = units.metres_per_unit * 1000.0;
  std::printf("%4s  %-28s %-20s %-5s %7s %9s %9s %19s\n", "BAP", "name", "joint", "axis", "frames", "min", "max",
              "range (deg or mm)");
  std::map<int, std::string> dofs;  // joint -> DOFs used
  for (std::size_t i = 0; i < ranges.size() && i < static_cast<std::size_t>(kNumBaps); ++i) {
    const BapRange& r = ranges[i];
    if (!r.frames) continue;
    const int n = static_cast<int>(i) + 1;
    const BapDof d = bap_dof(n, BapConvention::kVisage);
    std::string axis = "-";
    if (d.kind != BapDofKind::kNone) {
      const glm::vec3 a = d.axis;
      axis = std::string(d.kind == BapDofKind::kTranslation ? "t" : (a.x + a.y + a.z < 0 ? "-" : "+")) +
             (a.x != 0.0f ? "X" : a.y != 0.0f ? "Y" : "Z");
    }
    char range[64] = "-";
    if (d.kind == BapDofKind::kRotation)
      std::snprintf(range, sizeof range, "%.1f..%.1f deg", r.min * deg_per_unit, r.max * deg_per_unit);
    else if (d.kind == BapDofKind::kTranslation)
      std::snprintf(range, sizeof range, "%.4g..%.4g mm", r.min * mm_per_unit, r.max * mm_per_unit);
    const std::string name = bap_name(n);
    const char* joint = d.joint >= 0 ? hanim_joint(d.joint).name : "-";
    std::printf("%4d  %-28s %-20s %-5s %7lld %9lld %9lld %19s\n", n, name.c_str(), joint, axis.c_str(), r.frames, r.min,
                r.max, range);
    if (d.joint >= 0 && (r.min != 0 || r.max != 0)) {
      const auto us = name.find('_', name.rfind(joint, 0) == 0 ? std::string(joint).size() : 0);
      dofs[d.joint] += (dofs[d.joint].empty() ? "" : ",") + (us == std::string::npos ? name : name.substr(us + 1));
    }
  }
  std::printf("joints moved (a BAP value other than 0): %zu\n", dofs.size());
  for (const auto& [j, list] : dofs) std::printf("  %-20s %s\n", hanim_joint(j).name, list.c_str());
  // Extension BAPs: no generic meaning (spec §1.1); a body may define one.
  int masked = 0;
  std::string set;
  for (std::size_t i = kNumBapsV31; i < ranges.size() && i < static_cast<std::size_t>(kNumBaps); ++i) {
    const BapRange& r = ranges[i];
    masked += r.frames > 0;
    if (r.frames && (r.min != 0 || r.max != 0))
      set += " " + std::to_string(i + 1) + " (" + std::to_string(r.min) + ".." + std::to_string(r.max) + ")";
  }
  std::printf("extension BAPs (187-296, meaning defined by the body): %d masked, set (a value other than 0):%s\n", masked,
              set.empty() ? " none" : set.c_str());
}

}  // namespace fba::player
