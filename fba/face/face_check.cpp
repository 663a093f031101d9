// Face plausibility check. Based on: the MPEG-4 neutral-face frame and FAPU
// definitions (DESIGN.md, spec §2); proportions from typical adult faces
// (pupil distance ~6.3 cm, mouth width ~5 cm, eye-nose ~4 cm, nose-mouth ~2 cm).
#include "fba/face/face_check.h"

#include <cmath>
#include <cstdio>

#include "fba/face/mesh_topology.h"

namespace fba {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string fp_label(FpId id) { return to_string(id) + " (" + fp_info(id).description + ")"; }

bool finite3(const glm::vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

Status check_mesh_data(const Face& face, size_t mi) {
  const Mesh& m = face.meshes[mi];
  const std::string where = "mesh '" + m.name + "'";
  for (size_t v = 0; v < m.positions.size(); ++v)
    if (!finite3(m.positions[v]))
      return Status::error(Errc::kInvalidMesh, where + ": vertex " + std::to_string(v) + " is not finite");
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (m.triangles[t][k] >= m.positions.size())
        return Status::error(Errc::kInvalidMesh, where + ": triangle " + std::to_string(t) + " uses vertex " +
                                                     std::to_string(m.triangles[t][k]) + " of " +
                                                     std::to_string(m.positions.size()));
  if (!m.uvs.empty() && m.uvs.size() != m.positions.size())
    return Status::error(Errc::kInvalidMesh, where + ": " + std::to_string(m.uvs.size()) + " UVs for " +
                                                 std::to_string(m.positions.size()) + " vertices");
  if (!m.normals.empty() && m.normals.size() != m.positions.size())
    return Status::error(Errc::kInvalidMesh, where + ": " + std::to_string(m.normals.size()) + " normals for " +
                                                 std::to_string(m.positions.size()) + " vertices");
  if (m.texture >= static_cast<int>(face.textures.size()))
    return Status::error(Errc::kInvalidMesh, where + ": texture " + std::to_string(m.texture) + " does not exist");
  return Status::success();
}

}  // namespace

Status check_face(const Face& face, const FaceCheckOptions& options, FaceReport* report) {
  FaceReport r;
  if (face.meshes.empty()) return Status::error(Errc::kInvalidMesh, "face has no mesh");
  for (size_t mi = 0; mi < face.meshes.size(); ++mi)
    if (Status st = check_mesh_data(face, mi); !st) return st;
  const int skin = face.find_mesh(MeshRole::kSkin);
  if (skin < 0) return Status::error(Errc::kInvalidMesh, "face has no skin mesh (no mesh has the role 'skin')");

  // Mesh defects.
  for (size_t mi = 0; mi < face.meshes.size(); ++mi) {
    const Mesh& m = face.meshes[mi];
    const std::string where = "mesh '" + m.name + "'";
    if (m.triangles.empty()) {
      if (static_cast<int>(mi) == skin) return Status::error(Errc::kInvalidMesh, where + " (skin) has no triangles");
      r.warnings.push_back(where + " has no triangles");
      continue;
    }
    MeshTopology topo;
    if (Status st = build_topology(m, &topo); !st) return st;
    const size_t nt = m.triangles.size();
    if (!topo.degenerate_triangles.empty()) {
      if (static_cast<int>(mi) == skin && topo.degenerate_triangles.size() == nt)
        return Status::error(Errc::kInvalidMesh, where + " (skin): all " + std::to_string(nt) + " triangles are degenerate");
      r.warnings.push_back(where + ": " + std::to_string(topo.degenerate_triangles.size()) + " of " + std::to_string(nt) +
                           " triangles are degenerate (first: " + std::to_string(topo.degenerate_triangles[0]) + ")");
    }
    if (!topo.nonmanifold_edges.empty()) {
      const TopoEdge& e = topo.edges[topo.nonmanifold_edges[0]];
      const std::string msg = where + ": " + std::to_string(topo.nonmanifold_edges.size()) +
                              " non-manifold edges (first: vertices " + std::to_string(e.a) + "-" + std::to_string(e.b) +
                              ", " + std::to_string(e.face_count) + " faces)";
      if (static_cast<int>(mi) == skin) return Status::error(Errc::kInvalidMesh, msg);
      r.warnings.push_back(msg);
    }
    if (!topo.nonmanifold_vertices.empty())
      r.warnings.push_back(where + ": " + std::to_string(topo.nonmanifold_vertices.size()) +
                           " non-manifold (bow-tie) vertices (first: " + std::to_string(topo.nonmanifold_vertices[0]) + ")");
    if (!topo.inconsistent_edges.empty())
      r.warnings.push_back(where + ": " + std::to_string(topo.inconsistent_edges.size()) +
                           " edges with inconsistent triangle winding");
  }

  // Feature points: indices and positions.
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    const auto& fp = face.fps[static_cast<size_t>(d)];
    if (!fp) continue;
    const FpId id = fp_from_dense_index(d);
    if (fp->mesh >= 0 || fp->vertex >= 0) {
      if (fp->mesh < 0 || fp->mesh >= static_cast<int>(face.meshes.size()))
        return Status::error(Errc::kOutOfRange, "feature point " + fp_label(id) + ": mesh " + std::to_string(fp->mesh) +
                                                    " does not exist");
      const Mesh& m = face.meshes[static_cast<size_t>(fp->mesh)];
      if (fp->vertex < 0 || fp->vertex >= static_cast<int>(m.positions.size()))
        return Status::error(Errc::kOutOfRange, "feature point " + fp_label(id) + ": vertex " + std::to_string(fp->vertex) +
                                                    " out of range (mesh '" + m.name + "' has " +
                                                    std::to_string(m.positions.size()) + ")");
    }
    if (!finite3(fp->position))
      return Status::error(Errc::kOutOfRange, "feature point " + fp_label(id) + ": position is not finite");
  }

  // Frame relations.
  auto has = [&](FpId id) { return face.has_fp(id); };
  auto pos = [&](FpId id) { return face.fp_position(id); };
  for (const FpInfo& info : fp_table()) {
    if (info.side != Side::kLeft || !has(info.id) || !has(info.twin)) continue;
    const glm::vec3 l = pos(info.id), rt = pos(info.twin);
    if (!(l.x > rt.x))
      return Status::error(Errc::kInvalidMesh, "feature point " + fp_label(info.id) + " is at x = " + num(l.x) +
                                                   ", not left (+X) of " + to_string(info.twin) + " at x = " + num(rt.x) +
                                                   ": the face is mirrored or looks along -Z");
  }
  struct Above {
    FpId upper, lower;
    const char* what;
  };
  const Above above[] = {{{3, 5}, {9, 15}, "eyes above the nose"}, {{3, 6}, {9, 15}, "eyes above the nose"},
                         {{9, 15}, {2, 2}, "mouth below the nose"}, {{9, 15}, {8, 1}, "mouth below the nose"},
                         {{8, 1}, {8, 2}, "upper lip above the lower lip"}, {{8, 2}, {2, 1}, "chin below the mouth"},
                         {{4, 1}, {3, 1}, "eyebrows above the eyes"}, {{4, 2}, {3, 2}, "eyebrows above the eyes"},
                         {{11, 1}, {4, 1}, "hairline above the eyebrows"}};
  for (const Above& a : above) {
    if (!has(a.upper) || !has(a.lower)) continue;
    if (!(pos(a.upper).y > pos(a.lower).y))
      return Status::error(Errc::kInvalidMesh, "feature point " + fp_label(a.upper) + " (y = " + num(pos(a.upper).y) +
                                                   ") is not above " + fp_label(a.lower) + " (y = " + num(pos(a.lower).y) +
                                                   "): expected " + a.what + " with +Y up");
  }
  if (has({9, 3}) && has({3, 7}) && has({3, 12})) {
    const float eye_z = 0.5f * (pos({3, 7}).z + pos({3, 12}).z);
    if (!(pos({9, 3}).z > eye_z))
      return Status::error(Errc::kInvalidMesh, "feature point " + fp_label({9, 3}) + " (z = " + num(pos({9, 3}).z) +
                                                   ") is not in front of the outer eye corners 3.7/3.12 (z = " + num(eye_z) +
                                                   "): the face must look along +Z");
  }
  // FAPU.
  {
    Fapu f;
    const Status st = compute_fapu(face.fp_lookup(), &f);
    if (st.ok()) {
      r.has_fapu = true;
      r.fapu = f;
      const double es_mw = f.es0 / f.mw0, ens_mns = f.ens0 / f.mns0;
      if (es_mw < 0.9 || es_mw > 2.2)
        r.warnings.push_back("ES0 / MW0 = " + num(es_mw) + " is outside human proportions (0.9 .. 2.2)");
      if (ens_mns < 1.0 || ens_mns > 4.0)
        r.warnings.push_back("ENS0 / MNS0 = " + num(ens_mns) + " is outside human proportions (1.0 .. 4.0)");
    } else if (st.code == Errc::kMissingFeaturePoint && !options.require_fapu) {
      r.warnings.push_back(st.message);
    } else {
      return st;
    }
  }

  if (has({2, 10}) && has({2, 1}) && pos({2, 10}).y < pos({2, 1}).y)
    r.warnings.push_back("feature point " + fp_label({2, 10}) + " (y = " + num(pos({2, 10}).y) + ") is below " +
                         fp_label({2, 1}) + " (y = " + num(pos({2, 1}).y) + ")");
  // Centre points off the midline.
  if (r.has_fapu) {
    double mid = 0;
    int n = 0;
    for (const FpInfo& info : fp_table())
      if (info.side == Side::kLeft && has(info.id) && has(info.twin)) {
        mid += 0.5 * (pos(info.id).x + pos(info.twin).x);
        ++n;
      }
    if (n > 0) {
      mid /= n;
      for (const FpInfo& info : fp_table()) {
        if (info.side != Side::kCenter || !has(info.id) || info.id.group == 6) continue;
        const double off = std::fabs(pos(info.id).x - mid);
        if (off > 0.05 * r.fapu.es0)
          r.warnings.push_back("feature point " + fp_label(info.id) + " is " + num(off) +
                               " off the midline x = " + num(mid) + " (more than 5% of ES0)");
      }
    }
  }
  if (report) *report = std::move(r);
  return Status::success();
}

}  // namespace fba
