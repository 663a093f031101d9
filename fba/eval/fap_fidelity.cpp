#include "fba/eval/fap_fidelity.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "fba/mapping/animate.h"
#include "fba/rig/fold_limiter.h"

namespace fba {
namespace {

bool vertex_fp(const Face& face, FpId id, int* mesh, int* vertex) {
  if (!face.has_fp(id)) return false;
  const FeaturePoint& fp = *face.fps[fp_dense_index(id)];
  if (fp.mesh < 0 || fp.mesh >= static_cast<int>(face.meshes.size())) return false;
  if (fp.vertex < 0 || fp.vertex >= static_cast<int>(face.meshes[fp.mesh].positions.size())) return false;
  *mesh = fp.mesh;
  *vertex = fp.vertex;
  return true;
}

Status check_rig_matches(const Face& face, const Rig& rig) {
  if (rig.neutral.size() != face.meshes.size())
    return Status::error(Errc::kInvalidArgument, "rig has " + std::to_string(rig.neutral.size()) +
                                                     " meshes, face '" + face.name + "' has " +
                                                     std::to_string(face.meshes.size()));
  for (size_t m = 0; m < face.meshes.size(); ++m)
    if (rig.neutral[m].size() != face.meshes[m].positions.size())
      return Status::error(Errc::kInvalidArgument, "rig mesh " + std::to_string(m) + " has " +
                                                       std::to_string(rig.neutral[m].size()) + " vertices, face has " +
                                                       std::to_string(face.meshes[m].positions.size()));
  return Status::success();
}

double chord(double angle_rad, double radius) { return 2.0 * std::sin(std::min(std::abs(angle_rad), 3.14159265358979) / 2.0) * radius; }

bool is_rotation(const FapInfo& f) { return f.motion == Motion::kRotation; }

// The FP whose motion shows FAP n: its own FP, except for the head (FP 7.1 is
// the pivot): the nose tip 9.3 or another vertex FP away from the pivot.
bool measured_fp(const Face& face, const Rig& rig, int n, FpId* id, int* mesh, int* vertex) {
  const FapInfo& f = fap_info(n);
  if (n >= 48 && n <= 50) {
    const glm::vec3 pivot = rig.joints[kJointHead].pivot;
    for (FpId c : {FpId{9, 3}, FpId{2, 1}, FpId{9, 15}, FpId{3, 5}, FpId{8, 1}})
      if (vertex_fp(face, c, mesh, vertex) && glm::length(face.meshes[*mesh].positions[*vertex] - pivot) > 0.0f) {
        *id = c;
        return true;
      }
    *id = f.fp;
    return false;
  }
  *id = f.fp;
  return vertex_fp(face, f.fp, mesh, vertex);
}

}  // namespace

int fap_default_range(int n) {
  const FapInfo& f = fap_info(n);
  return f.motion == Motion::kRotation ? f.i_max * f.qp : f.i_max;
}

int fap_test_value(int n) { return fap_default_range(n) / 4; }

// Based on: the linearity of the rig in the field weights (Wang summation):
// the FP's motion is the sum of each term's gain·|v|·delta at the FP.
double fap_drive_shares(const Rig& rig, int n, double v, int mesh, int vertex, std::vector<DriveShare>* out) {
  out->clear();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (n < 1 || n > kNumFaps || v == 0.0) return kNaN;
  const FapInfo& f = fap_info(n);
  const FapDrive& drive = rig.drives[n - 1];
  if (drive.action != FapAction::kFields || f.motion != Motion::kTranslation || f.axis == Axis::kNone) return kNaN;
  const glm::dvec3 e = axis_vector(f.axis) * static_cast<double>(f.sign);
  const double target = v * rig.fapu.unit(f.unit);  // along e
  if (!(std::abs(target) > 0.0)) return kNaN;
  const auto& terms = v > 0 ? drive.positive : drive.negative;
  double muscle = 0.0;
  for (const FapTerm& t : terms) {
    if (t.field >= rig.fields.size()) continue;
    const DisplacementField& field = rig.fields[t.field];
    glm::dvec3 d(0.0);
    for (const FieldPart& p : field.parts) {
      if (p.mesh != mesh) continue;
      auto it = std::lower_bound(p.vertices.begin(), p.vertices.end(), static_cast<std::uint32_t>(vertex));
      if (it != p.vertices.end() && *it == static_cast<std::uint32_t>(vertex))
        d = glm::dvec3(p.deltas[it - p.vertices.begin()]);
    }
    d *= static_cast<double>(t.gain) * std::abs(v);
    DriveShare s;
    s.field = field.name;
    s.muscle = field.kind == FieldKind::kMuscle;
    const double along = glm::dot(d, e);
    s.share = along / target;
    s.off_axis = glm::length(d - along * e) / std::abs(target);
    if (s.muscle) muscle += s.share;
    out->push_back(std::move(s));
  }
  return muscle;
}

std::string fap_drive_note(const Rig& rig, int n, int sign) {
  const std::string& note = rig.drives[n - 1].note;
  const std::string tag = sign > 0 ? "+: " : "-: ";
  const size_t at = note.rfind(tag, 0) == 0 ? 0 : note.find("; " + tag);
  if (at == std::string::npos) return note;
  const size_t from = at == 0 ? tag.size() : at + 2 + tag.size();
  const size_t end = note.find(sign > 0 ? "; -: " : "; +: ", from);
  return note.substr(from, end == std::string::npos ? std::string::npos : end - from);
}

Status evaluate_fap_fidelity(const Face& face, const Rig& rig, std::vector<FapFidelityRow>* rows, bool limit_folds) {
  if (Status s = check_rig_matches(face, rig); !s) return s;
  RigFrame frame = make_frame(rig);
  frame.limit_folds = limit_folds;
  FapValues values;
  for (int n = 3; n <= kNumFaps; ++n) {
    const FapInfo& f = fap_info(n);
    const FapDrive& drive = rig.drives[n - 1];
    for (int sgn : {+1, -1}) {
      if (sgn < 0 && f.unidirectional) continue;
      FapFidelityRow row;
      row.fap = n;
      row.value = sgn * fap_test_value(n);
      row.drive_note = fap_drive_note(rig, n, sgn);
      int mesh = -1, vertex = -1;
      const bool have_fp = measured_fp(face, rig, n, &row.fp, &mesh, &vertex);
      if (drive.action == FapAction::kNone) {
        row.reason = drive.note.empty() ? "the rig does not drive this FAP" : drive.note;
        rows->push_back(row);
        continue;
      }
      if (!have_fp) {
        row.reason = "FP " + to_string(row.fp) + " is not a vertex of this face";
        rows->push_back(row);
        continue;
      }
      row.shown = true;
      row.muscle_share = fap_drive_shares(rig, n, row.value, mesh, vertex, &row.drive);
      values.clear();
      values.set(n, row.value);
      animate(rig, values, &frame);
      row.folded = frame.fold.folded;
      const glm::dvec3 p0(rig.neutral[mesh][vertex]);
      const glm::dvec3 p1(frame.positions[mesh][vertex]);
      const glm::dvec3 d = p1 - p0;
      const double len = glm::length(d);
      if (f.motion == Motion::kTranslation) {
        const glm::dvec3 e = axis_vector(f.axis) * static_cast<double>(f.sign);
        row.target = row.value * rig.fapu.unit(f.unit);
        row.moved = glm::dot(d, e);
        // Direction cosine with the target direction (-e for a negative value).
        row.cosine = len > 0 ? row.moved / len * (row.value < 0 ? -1.0 : 1.0) : 0.0;
        row.ok = std::abs(row.moved - row.target) <= 0.10 * std::abs(row.target) && row.cosine >= 0.95;
        if (!row.ok)
          row.reason = std::abs(row.moved - row.target) > 0.10 * std::abs(row.target) ? "displacement off by more than 10%"
                                                                                    : "direction cosine below 0.95";
      } else if (is_rotation(f) && f.axis != Axis::kNone && drive.joint >= 0) {
        const glm::dvec3 e = axis_vector(f.axis);
        const glm::dvec3 pivot(rig.joints[drive.joint].pivot);
        row.target = row.value * kAngleUnitRad * f.sign;
        const glm::dvec3 r0 = p0 - pivot, r1 = p1 - pivot;
        const glm::dvec3 a0 = r0 - glm::dot(r0, e) * e, a1 = r1 - glm::dot(r1, e) * e;
        row.moved = std::atan2(glm::dot(e, glm::cross(a0, a1)), glm::dot(a0, a1));
        const glm::dquat q = glm::angleAxis(row.target, e);
        const glm::dvec3 expect = q * r0 - r0;
        const double le = glm::length(expect);
        row.cosine = len > 0 && le > 0 ? glm::dot(d, expect) / (len * le) : 0.0;
        row.ok = std::abs(row.moved - row.target) <= 0.05 * std::abs(row.target) && row.cosine >= 0.95;
        if (!row.ok)
          row.reason = std::abs(row.moved - row.target) > 0.05 * std::abs(row.target) ? "angle off by more than 5%"
                                                                                    : "direction cosine below 0.95";
      } else {
        // Pupil dilation, tongue roll: no axis to measure along.
        row.moved = len;
        row.reason = "not measurable: no axis (" + std::string(f.motion == Motion::kScale ? "dilation" : "bending") + ")";
      }
      rows->push_back(row);
    }
  }
  return Status::success();
}

bool is_joint_fap(int n) { return n == 3 || n == 14 || n == 15 || (n >= 23 && n <= 28) || (n >= 48 && n <= 50); }

Status evaluate_combined_fidelity(const Face& face, const Rig& rig, const FapValues& values,
                                  std::vector<CombinedFpRow>* rows) {
  if (Status s = check_rig_matches(face, rig); !s) return s;
  RigFrame base = make_frame(rig), full = make_frame(rig);
  FapValues joints;
  for (int n = 3; n <= kNumFaps; ++n)
    if (is_joint_fap(n)) joints.set(n, values.get(n));
  animate(rig, joints, &base);
  animate(rig, values, &full);
  std::array<glm::dvec3, kNumFeaturePoints> own{};
  for (int n = 3; n <= kNumFaps; ++n) {
    const FapInfo& f = fap_info(n);
    const double v = values.get(n);
    if (is_joint_fap(n) || f.motion != Motion::kTranslation || v == 0 || !std::isfinite(v)) continue;
    own[fp_dense_index(f.fp)] += fap_target_displacement(rig.fapu, n, v);
  }
  std::vector<CombinedFpRow> all;
  double largest = 0;
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    const FpId id = fp_from_dense_index(d);
    int mesh = -1, vertex = -1;
    // Only FPs that a translation FAP of the frame addresses: the others may
    // move with their neighbours as skin does; the standard says nothing of them.
    if (own[d] == glm::dvec3(0.0) || !vertex_fp(face, id, &mesh, &vertex)) continue;
    CombinedFpRow r;
    r.fp = id;
    const glm::dvec3 p0(rig.neutral[mesh][vertex]);
    r.target = glm::dvec3(base.positions[mesh][vertex]) - p0 + own[d];
    r.moved = glm::dvec3(full.positions[mesh][vertex]) - p0;
    largest = std::max(largest, glm::length(r.target));
    all.push_back(r);
  }
  for (CombinedFpRow& r : all) {
    const double t = glm::length(r.target);
    if (t < 0.05 * largest || t == 0) continue;
    r.error = glm::length(r.moved - r.target) / t;
    rows->push_back(r);
  }
  return Status::success();
}

Status check_fap_extremes(const Face& face, const Rig& rig, std::vector<ExtremeCheck>* out) {
  if (Status s = check_rig_matches(face, rig); !s) return s;
  RigFrame frame = make_frame(rig);
  FapValues values;
  std::vector<double> min_edge;
  for (size_t m = 0; m < face.meshes.size(); ++m) min_edge.push_back(fold_min_edge(rig.neutral[m], face.meshes[m].triangles));
  for (int n = 3; n <= kNumFaps; ++n) {
    const FapInfo& f = fap_info(n);
    const FapDrive& drive = rig.drives[n - 1];
    if (drive.action == FapAction::kNone) continue;
    for (int sgn : {+1, -1}) {
      if (sgn < 0 && f.unidirectional) continue;
      ExtremeCheck c;
      c.fap = n;
      c.value = sgn * fap_default_range(n);
      values.clear();
      values.set(n, c.value);
      animate(rig, values, &frame);
      glm::dvec3 pivot(0.0);
      if (drive.joint >= 0) pivot = glm::dvec3(rig.joints[drive.joint].pivot);
      double radius = 0.0;
      glm::dvec3 centroid(0.0);
      int moved_count = 0;
      for (size_t m = 0; m < rig.neutral.size(); ++m) {
        for (size_t v = 0; v < rig.neutral[m].size(); ++v) {
          const glm::dvec3 p0(rig.neutral[m][v]), p1(frame.positions[m][v]);
          if (!std::isfinite(p1.x) || !std::isfinite(p1.y) || !std::isfinite(p1.z)) {
            c.finite = false;
            continue;
          }
          const double d = glm::length(p1 - p0);
          c.max_move = std::max(c.max_move, d);
          if (d > 0) {
            radius = std::max(radius, glm::length(p0 - pivot));
            centroid += p0;
            ++moved_count;
          }
        }
        c.flipped += count_flipped_skinned(rig, frame.pose, static_cast<int>(m), frame.positions[m], face.meshes[m].triangles,
                                           min_edge[m]);
      }
      if (is_rotation(f)) {
        if (f.axis == Axis::kNone && moved_count > 0) {
          // A bending (tongue roll): bound by a rotation of the moving part about its centroid.
          centroid /= moved_count;
          radius = 0;
          for (size_t m = 0; m < rig.neutral.size(); ++m)
            for (size_t v = 0; v < rig.neutral[m].size(); ++v)
              if (glm::length(glm::dvec3(frame.positions[m][v]) - glm::dvec3(rig.neutral[m][v])) > 0)
                radius = std::max(radius, glm::length(glm::dvec3(rig.neutral[m][v]) - centroid));
        }
        c.bound = 2.0 * chord(c.value * kAngleUnitRad, radius);
      } else {
        c.bound = 2.0 * std::abs(c.value) * rig.fapu.unit(f.unit);
      }
      out->push_back(c);
    }
  }
  return Status::success();
}

double rig_radius(const Rig& rig) {
  const glm::dvec3 pivot(rig.joints[kJointHead].pivot);
  double r = 0;
  for (const auto& mesh : rig.neutral)
    for (const glm::vec3& p : mesh) r = std::max(r, glm::length(glm::dvec3(p) - pivot));
  return r;
}

double explosion_bound(const Rig& rig, const std::array<double, kNumFaps>& values, double radius) {
  double sum = 0;
  for (int n = 3; n <= kNumFaps; ++n) {
    const double v = values[n - 1];
    if (v == 0 || !std::isfinite(v)) continue;
    const FapInfo& f = fap_info(n);
    if (is_rotation(f))
      sum += chord(v * kAngleUnitRad, radius);
    else
      sum += std::abs(v) * rig.fapu.unit(f.unit);
  }
  return 2.0 * sum + 1e-4 * radius;
}

}  // namespace fba
