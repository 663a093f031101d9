// Based on: see body_head.h (head region from the head joints' skin weights;
// placement by fba/face/fp_placement on the head as on any face).
#include "fba/body/body_head.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "fba/body/hanim.h"
#include "fba/face/mouth_cut.h"

namespace fba {
namespace {

// Per body mesh, per body vertex: the head face vertex, or -1.
std::vector<std::vector<int>> inverse_map(const Body& body, const BodyHead& head) {
  std::vector<std::vector<int>> inv(body.meshes.meshes.size());
  for (std::size_t m = 0; m < inv.size(); ++m) inv[m].assign(body.meshes.meshes[m].positions.size(), -1);
  for (std::size_t fm = 0; fm < head.body_mesh.size(); ++fm)
    for (std::size_t v = 0; v < head.body_vertex[fm].size(); ++v)
      inv[static_cast<std::size_t>(head.body_mesh[fm])][head.body_vertex[fm][v]] = static_cast<int>(v);
  return inv;
}

// Index of the face mesh taken from body mesh m, or -1.
int face_mesh_of(const BodyHead& head, int body_mesh) {
  for (std::size_t fm = 0; fm < head.body_mesh.size(); ++fm)
    if (head.body_mesh[fm] == body_mesh) return static_cast<int>(fm);
  return -1;
}

// Step 2 of place_body_fps: the stomion on the outer midline profile, -1 if
// none. A midline vertex is on the outer profile unless another midline
// vertex within 0.05 window heights in y lies 0.1 window heights further in
// front (an inner lip or mouth-bag vertex, about 6 mm behind on MakeHuman).
int outer_stomion(const Mesh& skin, double x0, double y_top, double y_bottom, double min_z, double width) {
  const double h = y_top - y_bottom;
  if (!(h > 0.0)) return -1;
  std::vector<int> mid;
  for (std::size_t v = 0; v < skin.positions.size(); ++v) {
    const glm::vec3& p = skin.positions[v];
    if (std::fabs(p.x - x0) <= 0.01 * width && p.y < y_top && p.y >= y_bottom && p.z >= min_z) mid.push_back(static_cast<int>(v));
  }
  std::vector<int> prof;  // outer vertices, top to bottom
  for (int v : mid) {
    const glm::vec3& p = skin.positions[static_cast<std::size_t>(v)];
    bool outer = true;
    for (int u : mid) {
      const glm::vec3& q = skin.positions[static_cast<std::size_t>(u)];
      if (std::fabs(q.y - p.y) < 0.05 * h && q.z > p.z + 0.1 * h) outer = false;
    }
    if (outer) prof.push_back(v);
  }
  std::sort(prof.begin(), prof.end(), [&](int l, int r) {
    return skin.positions[static_cast<std::size_t>(l)].y > skin.positions[static_cast<std::size_t>(r)].y;
  });
  auto z = [&](std::size_t i) { return skin.positions[static_cast<std::size_t>(prof[i])].z; };
  // The lowest local minimum with a local maximum (the lower lip's bulge) below it.
  int best = -1;
  for (std::size_t i = 1; i + 1 < prof.size(); ++i) {
    if (!(z(i) <= z(i - 1) && z(i) <= z(i + 1))) continue;
    for (std::size_t k = i + 1; k + 1 < prof.size(); ++k)
      if (z(k) >= z(k - 1) && z(k) >= z(k + 1) && z(k) > z(i)) {
        best = static_cast<int>(i);
        break;
      }
  }
  return best < 0 ? -1 : prof[static_cast<std::size_t>(best)];
}

}  // namespace

Status extract_body_head(const Body& body, BodyHead* out) {
  auto bad = [&](const std::string& what) {
    return Status::error(Errc::kInvalidMesh, "body '" + body.name + "': head: " + what);
  };
  const int skin = body.meshes.find_mesh(MeshRole::kSkin);
  if (skin < 0) return bad("no skin mesh");
  std::vector<bool> head_joint(body.joints.size(), false);
  bool any = false;
  for (std::size_t j = 0; j < body.joints.size(); ++j) {
    const std::string& n = body.joints[j].name;
    head_joint[j] = n == "skullbase" || n == "l_eyeball_joint" || n == "r_eyeball_joint";
    any |= n == "skullbase";
  }
  if (!any) return bad("no skullbase joint");
  BodyHead head;
  head.face.name = body.name;
  // The skin's head part.
  {
    const Mesh& src = body.meshes.meshes[static_cast<std::size_t>(skin)];
    const SkinWeights& sw = body.skin[static_cast<std::size_t>(skin)];
    std::vector<int> index(src.positions.size(), -1);
    Mesh mesh;
    mesh.name = src.name;
    mesh.role = MeshRole::kSkin;
    mesh.base_color = src.base_color;
    std::vector<std::uint32_t> back;
    for (std::size_t v = 0; v < src.positions.size(); ++v) {
      float w = 0.0f;
      for (int k = 0; k < kMaxInfluences; ++k)
        if (head_joint[sw.joints[v][static_cast<std::size_t>(k)]]) w += sw.weights[v][k];
      if (w < kHeadRegionWeight) continue;
      index[v] = static_cast<int>(mesh.positions.size());
      mesh.positions.push_back(src.positions[v]);
      if (src.normals.size() == src.positions.size()) mesh.normals.push_back(src.normals[v]);
      if (src.uvs.size() == src.positions.size()) mesh.uvs.push_back(src.uvs[v]);
      back.push_back(static_cast<std::uint32_t>(v));
    }
    for (std::size_t ti = 0; ti < src.triangles.size(); ++ti) {
      const glm::uvec3& t = src.triangles[ti];
      const int a = index[t.x], b = index[t.y], c = index[t.z];
      if (a >= 0 && b >= 0 && c >= 0) {
        mesh.triangles.emplace_back(static_cast<unsigned>(a), static_cast<unsigned>(b), static_cast<unsigned>(c));
        head.skin_triangle.push_back(static_cast<std::uint32_t>(ti));
      }
    }
    if (mesh.triangles.empty()) return bad("no skin triangle is carried by the head joints");
    if (mesh.normals.size() != mesh.positions.size()) compute_normals(mesh);
    head.face.meshes.push_back(std::move(mesh));
    head.body_mesh.push_back(skin);
    head.body_vertex.push_back(std::move(back));
  }
  // The helper meshes, whole.
  for (std::size_t m = 0; m < body.meshes.meshes.size(); ++m) {
    const Mesh& src = body.meshes.meshes[m];
    if (static_cast<int>(m) == skin || src.role == MeshRole::kSkin || src.role == MeshRole::kOther) continue;
    head.face.meshes.push_back(src);
    head.body_mesh.push_back(static_cast<int>(m));
    std::vector<std::uint32_t> all(src.positions.size());
    for (std::size_t v = 0; v < all.size(); ++v) all[v] = static_cast<std::uint32_t>(v);
    head.body_vertex.push_back(std::move(all));
  }
  // The body's feature points on the head's vertices.
  const auto inv = inverse_map(body, head);
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    const auto& fp = body.meshes.fps[static_cast<std::size_t>(d)];
    if (!fp) continue;
    FeaturePoint out_fp;
    out_fp.position = fp->position;
    if (fp->mesh >= 0 && fp->vertex >= 0) {
      const int fm = face_mesh_of(head, fp->mesh);
      const int v = inv[static_cast<std::size_t>(fp->mesh)][static_cast<std::size_t>(fp->vertex)];
      if (fm >= 0 && v >= 0) {
        out_fp.mesh = fm;
        out_fp.vertex = v;
      }
    }
    head.face.fps[static_cast<std::size_t>(d)] = out_fp;
  }
  *out = std::move(head);
  return Status::success();
}

std::size_t open_eye_sockets(Body* body) {
  const int skin = body->meshes.find_mesh(MeshRole::kSkin);
  if (skin < 0) return 0;
  Mesh& mesh = body->meshes.meshes[static_cast<std::size_t>(skin)];
  std::vector<bool> inside(mesh.positions.size(), false);
  for (const MeshRole role : {MeshRole::kEyeLeft, MeshRole::kEyeRight}) {
    const int e = body->meshes.find_mesh(role);
    if (e < 0 || body->meshes.meshes[static_cast<std::size_t>(e)].positions.empty()) continue;
    const auto& eye = body->meshes.meshes[static_cast<std::size_t>(e)].positions;
    glm::vec3 c(0.0f);
    for (const auto& p : eye) c += p;
    c /= static_cast<float>(eye.size());
    float r = 0.0f;
    for (const auto& p : eye) r += glm::length(p - c);
    r = 0.98f * r / static_cast<float>(eye.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v)
      if (glm::length(mesh.positions[v] - c) < r) inside[v] = true;
  }
  const std::size_t before = mesh.triangles.size();
  std::vector<glm::uvec3> kept;
  kept.reserve(before);
  for (const glm::uvec3& t : mesh.triangles)
    if (!(inside[t.x] || inside[t.y] || inside[t.z])) kept.push_back(t);
  mesh.triangles = std::move(kept);
  return before - mesh.triangles.size();
}

Status place_body_fps(Body* body, PlacementReport* report) {
  std::vector<PlacedFp> stomion_rules;
  std::vector<std::string> notes;  // place_missing_fps replaces the report
  if (const std::size_t n = open_eye_sockets(body); n > 0)
    notes.push_back("eyes opened: " + std::to_string(n) + " skin triangles inside the eyeballs removed");
  BodyHead head;
  if (Status s = extract_body_head(*body, &head); !s.ok()) return s;
  const FpId k22{2, 2}, k23{2, 3}, k915{9, 15}, k35{3, 5}, k36{3, 6};
  if (!head.face.has_fp(k22) && !head.face.has_fp(k23)) {  // step 2
    Face first = head.face;
    PlacementReport scratch;
    if (Status s = place_missing_fps(&first, &scratch); !s.ok()) return s;
    if (first.has_fp(k915) && first.has_fp(k35) && first.has_fp(k36)) {
      const double y915 = first.fp_position(k915).y;
      const double ens0 = 0.5 * (first.fp_position(k35).y + first.fp_position(k36).y) - y915;
      const Mesh& skin = head.face.meshes[0];
      double lo = 1e30, hi = -1e30;
      for (const auto& p : skin.positions) lo = std::min(lo, double(p.x)), hi = std::max(hi, double(p.x));
      const int v = outer_stomion(skin, midline_x(first), y915, y915 - ens0, first.fp_position(k915).z - ens0, hi - lo);
      if (v >= 0) {
        // The face rule's proportions around the stomion (fba/face/fp_placement.h, closed mouth).
        const double x0 = midline_x(first), y = skin.positions[static_cast<std::size_t>(v)].y;
        const double es0 = first.fp_position(k35).x - first.fp_position(k36).x;
        auto put = [&](FpId id, int vertex, const std::string& rule) {
          FeaturePoint fp;
          fp.mesh = 0;
          fp.vertex = vertex;
          fp.position = skin.positions[static_cast<std::size_t>(vertex)];
          head.face.set_fp(id, fp);
          stomion_rules.push_back({id, rule});
        };
        auto front = [&](double x, double yy) { return project_front(skin, glm::vec2(float(x), float(yy)), 0.015f * float(hi - lo)); };
        put(k22, v, "stomion: deepest outer midline z minimum between the lip bulges (9.15 to 9.15 - ENS0)");
        put(k23, v, "stomion (closed mouth: 2.3 = 2.2)");
        put({2, 4}, front(x0 + 0.4 * es0, y), "x0 + 0.4 ES0 at the stomion's height (mouth width ~0.8 ES0)");
        put({2, 5}, front(x0 - 0.4 * es0, y), "x0 - 0.4 ES0 at the stomion's height");
      }
    }
  }
  // Step 4: open the mouth on the head (then step 3 places the inner lip on
  // the mouth loop), then on the body skin.
  {
    const std::size_t before = head.face.meshes[0].positions.size();
    std::string note;
    if (Status s = open_closed_mouth(&head.face, &note); !s.ok()) return s;
    if (!note.empty()) notes.push_back(note);
    if (Status s = place_missing_fps(&head.face, report); !s.ok()) return s;
    report->placed.insert(report->placed.begin(), stomion_rules.begin(), stomion_rules.end());
    Mesh& hs = head.face.meshes[0];
    const int skin = head.body_mesh[0];
    Mesh& bs = body->meshes.meshes[static_cast<std::size_t>(skin)];
    SkinWeights& sw = body->skin[static_cast<std::size_t>(skin)];
    auto& back = head.body_vertex[0];
    for (std::size_t v = before; v < hs.positions.size(); ++v) {  // a copy: the weights of the vertex it was split from
      std::size_t src = 0;
      float best = 1e30f;
      for (std::size_t u = 0; u < before; ++u) {
        const float d = glm::length(hs.positions[u] - hs.positions[v]);
        if (d < best) best = d, src = u;
      }
      const std::uint32_t bsrc = back[src];
      back.push_back(static_cast<std::uint32_t>(bs.positions.size()));
      bs.positions.push_back(hs.positions[v]);
      if (!bs.normals.empty()) bs.normals.push_back(bs.normals[bsrc]);
      if (!bs.uvs.empty()) bs.uvs.push_back(bs.uvs[bsrc]);
      sw.joints.push_back(sw.joints[bsrc]);
      sw.weights.push_back(sw.weights[bsrc]);
    }
    for (std::size_t v = 0; v < before; ++v) bs.positions[back[v]] = hs.positions[v];  // moved in place
    // The body skin's triangles: those outside the head, then the head's as they are now.
    std::vector<bool> in_head(bs.triangles.size(), false);
    for (std::uint32_t t : head.skin_triangle) in_head[t] = true;
    std::vector<glm::uvec3> tris;
    tris.reserve(bs.triangles.size());
    for (std::size_t t = 0; t < bs.triangles.size(); ++t)
      if (!in_head[t]) tris.push_back(bs.triangles[t]);
    for (const glm::uvec3& ht : hs.triangles) tris.emplace_back(back[ht.x], back[ht.y], back[ht.z]);
    bs.triangles = std::move(tris);
  }
  report->notes.insert(report->notes.begin(), notes.begin(), notes.end());
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    const auto& fp = head.face.fps[static_cast<std::size_t>(d)];
    if (!fp || body->meshes.fps[static_cast<std::size_t>(d)]) continue;
    FeaturePoint b = *fp;
    if (fp->mesh >= 0) {
      b.mesh = head.body_mesh[static_cast<std::size_t>(fp->mesh)];
      b.vertex = static_cast<int>(head.body_vertex[static_cast<std::size_t>(fp->mesh)][static_cast<std::size_t>(fp->vertex)]);
      b.position = body->meshes.meshes[static_cast<std::size_t>(b.mesh)].positions[static_cast<std::size_t>(b.vertex)];
    }
    body->meshes.fps[static_cast<std::size_t>(d)] = b;
  }
  return Status::success();
}

}  // namespace fba
