// Based on: see body_eval.h (rotation axis from the cross product of two
// displacements of a rigid rotation about a fixed point; mirror symmetry of
// the twins, shared/spec/mpeg4-bap.md §1.2 notes).
#include "fba/body/body_eval.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "fba/body/body_rig.h"
#include "fba/body/hanim.h"

namespace fba {
namespace {

constexpr std::int32_t kQuarter = 157080;

BapValues one(int n, std::int32_t v) {
  BapValues values{};
  values[static_cast<std::size_t>(n - 1)] = v;
  return values;
}

}  // namespace

Status evaluate_body(const Body& body, BapConvention convention, BodyEval* out) {
  BodyRig rig;
  const BapUnits units = bap_units(BapDialect::kMpeg4, "3.2");
  if (Status s = rig.init(body, convention, units); !s.ok()) return s;
  *out = BodyEval{};
  out->missing = rig.missing_joints();
  const std::size_t nj = body.joints.size();
  // in_subtree[a][b]: b is a or a descendant of a.
  std::vector<std::vector<bool>> in_subtree(nj, std::vector<bool>(nj, false));
  for (std::size_t b = 0; b < nj; ++b)
    for (int a = static_cast<int>(b); a >= 0; a = body.joints[static_cast<std::size_t>(a)].parent) in_subtree[static_cast<std::size_t>(a)][b] = true;
  BodyPose pose;
  BodyPositions pos;
  for (int n = 1; n <= kNumBaps; ++n) {
    // A standard rotation BAP, or an extension BAP the body gives a meaning to.
    BapDof d = bap_dof(n, convention);
    int j = d.kind == BapDofKind::kRotation ? rig.target_joint(d.joint) : -1;
    for (const BodyExtensionBap& e : body.extension_baps)
      if (e.bap == n) j = e.joint, d.axis = e.axis;
    if (j < 0) continue;
    const auto uj = static_cast<std::size_t>(j);
    // Rigid points of J's subtree: joint centres, then up to 400 skin vertices.
    std::vector<glm::dvec3> neutral;
    std::vector<std::pair<std::size_t, std::size_t>> verts;  // (mesh, vertex)
    for (std::size_t k = 0; k < nj; ++k)
      if (in_subtree[uj][k] && k != uj) neutral.emplace_back(body.joints[k].centre);
    std::vector<std::pair<std::size_t, std::size_t>> all;
    for (std::size_t m = 0; m < body.skin.size(); ++m)
      for (std::size_t v = 0; v < body.skin[m].weights.size(); ++v) {
        bool rigid = true;
        for (int k = 0; k < kMaxInfluences; ++k)
          if (body.skin[m].weights[v][k] > 0.0f && !in_subtree[uj][body.skin[m].joints[v][static_cast<std::size_t>(k)]]) rigid = false;
        if (rigid) all.emplace_back(m, v);
      }
    const std::size_t stride = all.size() / 400 + 1;
    for (std::size_t i = 0; i < all.size(); i += stride) verts.push_back(all[i]);
    for (const auto& [m, v] : verts) neutral.emplace_back(body.meshes.meshes[m].positions[v]);
    const glm::dvec3 c(body.joints[uj].centre);
    for (const int sign : {1, -1}) {
      BapEvalRow row;
      row.bap = n;
      row.joint = j;
      row.value = sign * kQuarter;
      row.expected = glm::dvec3(d.axis) * (row.value * units.radians_per_unit);
      rig.pose(one(n, row.value), &pose);
      rig.skin(pose, &pos);
      std::vector<glm::dvec3> posed;
      for (std::size_t k = 0; k < nj; ++k)
        if (in_subtree[uj][k] && k != uj) posed.emplace_back(pose.world[k][3]);
      for (const auto& [m, v] : verts) posed.emplace_back(pos[m][v]);
      // Axis from the two most independent displacements.
      double best = 0.0;
      glm::dvec3 axis(0.0);
      const std::size_t np = neutral.size();
      for (std::size_t a = 0; a < np; a += 1 + np / 60)
        for (std::size_t b = a + 1; b < np; b += 1 + np / 60) {
          const glm::dvec3 x = glm::cross(posed[a] - neutral[a], posed[b] - neutral[b]);
          if (glm::length(x) > best) best = glm::length(x), axis = x;
        }
      if (best > 1e-12) {
        axis = glm::normalize(axis);
        // Angle from the point farthest from the axis.
        double far = 0.0, angle = 0.0;
        for (std::size_t i = 0; i < np; ++i) {
          glm::dvec3 u = neutral[i] - c, w = posed[i] - c;
          u -= axis * glm::dot(u, axis);
          w -= axis * glm::dot(w, axis);
          if (glm::length(u) > far) {
            far = glm::length(u);
            angle = std::atan2(glm::dot(axis, glm::cross(u, w)), glm::dot(u, w));
          }
        }
        row.measured = axis * angle;
      }
      row.ok = glm::length(row.measured - row.expected) < 1e-3;
      out->rows.push_back(row);
    }
  }
  // Mirror twins on the posed skeleton.
  for (int n = 1; n < kNumBapsV31; ++n) {
    const std::string name = bap_name(n);
    if (name.rfind("l_", 0) != 0 || bap_name(n + 1) != "r_" + name.substr(2)) continue;
    const BapDof d = bap_dof(n, convention), dt = bap_dof(n + 1, convention);
    if (d.kind != BapDofKind::kRotation || dt.kind != BapDofKind::kRotation) continue;
    MirrorEvalRow row;
    row.left = n;
    row.right = n + 1;
    const std::int32_t v = 60000;
    rig.pose(one(n, v), &pose);
    std::vector<glm::dvec3> left(nj);
    for (std::size_t k = 0; k < nj; ++k) left[k] = glm::dvec3(pose.world[k][3]);
    rig.pose(one(n + 1, d.axis.x != 0.0f ? v : -v), &pose);
    for (std::size_t k = 0; k < nj; ++k) {
      const int twin = body.find_joint(hanim_joint(hanim_mirror(body.joints[k].hanim)).name);
      if (twin < 0) continue;
      const glm::dvec3 r(pose.world[static_cast<std::size_t>(twin)][3]);
      row.error = std::max(row.error, glm::length(left[k] - r * glm::dvec3(-1, 1, 1)));
    }
    row.ok = row.error < 1e-3;
    out->mirror.push_back(row);
  }
  return Status::success();
}

}  // namespace fba
