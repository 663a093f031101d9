#include "tests/support/muscle_share.h"

#include <glm/geometric.hpp>

#include "fba/eval/fap_fidelity.h"
#include "fba/standard/fap_table.h"

namespace fba::test {

std::vector<std::pair<int, int>> anatomical_drives() {
  std::vector<std::pair<int, int>> l = {{4, -1}, {5, -1},  {6, 1},   {6, -1}, {7, 1},   {7, -1}, {8, -1},
                                        {9, -1}, {10, -1}, {11, -1}, {12, 1}, {12, -1}, {13, 1}, {13, -1}};
  for (int n = 19; n <= 22; ++n) l.push_back({n, 1});
  for (int n : {31, 32}) {
    l.push_back({n, 1});
    l.push_back({n, -1});
  }
  for (int n = 33; n <= 42; ++n) l.push_back({n, 1});
  l.push_back({51, -1});
  l.push_back({52, -1});
  for (int n : {53, 54}) {
    l.push_back({n, 1});
    l.push_back({n, -1});
  }
  for (int n = 55; n <= 58; ++n) l.push_back({n, -1});
  for (int n : {59, 60}) {
    l.push_back({n, 1});
    l.push_back({n, -1});
  }
  l.push_back({61, -1});
  l.push_back({62, -1});
  l.push_back({63, 1});
  return l;
}

namespace {

glm::dvec3 delta_at(const DisplacementField& f, int mesh, int vertex) {
  for (const FieldPart& p : f.parts) {
    if (p.mesh != mesh) continue;
    for (size_t k = 0; k < p.vertices.size(); ++k)
      if (p.vertices[k] == static_cast<std::uint32_t>(vertex)) return glm::dvec3(p.deltas[k]);
  }
  return glm::dvec3(0.0);
}

}  // namespace

MuscleShare measure_muscle_share(const Face& face, const Rig& rig, int n, int sign) {
  const FapInfo& info = fap_info(n);
  const FeaturePoint& fp = *face.fps[fp_dense_index(info.fp)];
  glm::dvec3 e(0.0);
  e[info.axis == Axis::kX ? 0 : info.axis == Axis::kY ? 1 : 2] = static_cast<double>(info.sign * sign);
  const double v = fap_test_value(n);  // |v|
  const double target = v * rig.fapu.unit(info.unit);
  const FapDrive& d = rig.drives[n - 1];
  MuscleShare s;
  glm::dvec3 deformer(0.0);
  for (const FapTerm& t : sign > 0 ? d.positive : d.negative) {
    const DisplacementField& f = rig.fields[t.field];
    const glm::dvec3 m = static_cast<double>(t.gain) * v * delta_at(f, fp.mesh, fp.vertex);
    if (f.kind == FieldKind::kMuscle) {
      s.muscle += glm::dot(m, e) / target;
    } else {
      deformer += m;
    }
  }
  s.corrector = glm::length(deformer) / target;
  return s;
}

std::string row_name(int n, int sign) {
  return std::to_string(n) + (sign > 0 ? "+" : "-");
}

}  // namespace fba::test
