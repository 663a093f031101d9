// Mouth cut (fba/face/mouth_cut.h): a closed mouth is cut open along its mouth line.
// A synthetic closed-mouth grid (with a UV seam crossing the mouth) checks the
// cut exactly; cgal-head (closed mouth, samples/faces) checks the whole
// pipeline: load_face cuts it, a glTF round trip keeps the cut, the variants
// keep it, the jaw walks the paper's contour and opens without flips.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "fba/mapping/animate.h"
#include "tests/support/eval_faces.h"
#include "tests/support/face_variants.h"
#include "fba/standard/fapu.h"
#include "fba/muscles/influence_zone.h"
#include "fba/face/mesh_topology.h"
#include "fba/face/mouth_cut.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/io/face_io.h"
#include "player/io/gltf_face.h"
#include "tests/support/rig_test_faces.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

constexpr int kNx = 21, kNy = 11;  // grid columns (x = -2..2) and rows (y = -1..1), step 0.2
constexpr int kMid = 5;            // the mouth row (y = 0)
constexpr int kSeamCol = 10;       // x = 0: a UV seam (duplicated column)

// A gently curved sheet facing +Z, closed mouth along row kMid from column 5
// (x = -1, right corner 2.5) to column 15 (x = +1, left corner 2.4). Column
// kSeamCol is duplicated (a UV seam): triangles right of it use the copies.
struct Grid {
  Face face;
  int index[kNx][kNy];       // vertex of (column, row) for triangles left of the seam
  int seam_copy[kNy];        // the seam column's copies (used right of the seam)
};

Grid make_grid(bool with_seam = true) {
  Grid g;
  Mesh m;
  m.name = "grid";
  m.role = MeshRole::kSkin;
  auto add = [&](int i, int j, float u_shift) {
    const float x = -2.0f + 0.2f * static_cast<float>(i), y = -1.0f + 0.2f * static_cast<float>(j);
    m.positions.push_back({x, y, 1.0f - 0.05f * x * x - 0.05f * y * y});
    m.uvs.push_back({0.25f * x + 0.5f + u_shift, 0.5f - 0.5f * y});
    return static_cast<int>(m.positions.size()) - 1;
  };
  for (int i = 0; i < kNx; ++i)
    for (int j = 0; j < kNy; ++j) g.index[i][j] = add(i, j, 0.0f);
  for (int j = 0; j < kNy; ++j) g.seam_copy[j] = with_seam ? add(kSeamCol, j, 0.5f) : g.index[kSeamCol][j];
  auto at = [&](int i, int j, bool right_of_seam) {
    return static_cast<std::uint32_t>(i == kSeamCol && right_of_seam ? g.seam_copy[j] : g.index[i][j]);
  };
  for (int i = 0; i + 1 < kNx; ++i)
    for (int j = 0; j + 1 < kNy; ++j) {
      const bool right = i >= kSeamCol;  // the quad lies at x >= 0
      const std::uint32_t a = at(i, j, right), b = at(i + 1, j, right), c = at(i + 1, j + 1, right), d = at(i, j + 1, right);
      if ((i + j) % 2 == 0) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, c, d});
      }
    }
  compute_normals(m);
  g.face.meshes.push_back(std::move(m));
  auto fp = [&](FpId id, int i, int j) {
    FeaturePoint p;
    p.mesh = 0;
    p.vertex = g.index[i][j];
    p.position = g.face.meshes[0].positions[static_cast<size_t>(p.vertex)];
    g.face.set_fp(id, p);
  };
  fp({2, 4}, 15, kMid);
  fp({8, 3}, 15, kMid);
  fp({2, 5}, 5, kMid);
  fp({8, 4}, 5, kMid);
  fp({2, 2}, 10, kMid);
  fp({2, 3}, 10, kMid);
  fp({2, 6}, 13, kMid);
  fp({2, 8}, 13, kMid);
  fp({2, 7}, 7, kMid);
  fp({2, 9}, 7, kMid);
  fp({8, 1}, 10, kMid + 2);
  fp({8, 2}, 10, kMid - 2);
  return g;
}

// The boundary loop through vertex v, or nullptr.
const BoundaryLoop* loop_through(const MeshTopology& topo, std::uint32_t v) {
  const std::int32_t l = topo.loop_of_vertex(v);
  return l < 0 ? nullptr : &topo.boundary_loops[static_cast<size_t>(l)];
}

TEST(MouthCut, GridIsCutAlongItsMouthRow) {
  Grid g = make_grid();
  const Mesh before = g.face.meshes[0];
  MeshTopology topo0;
  ASSERT_TRUE(build_topology(before, &topo0).ok());
  EXPECT_TRUE(mouth_closed_in_mesh(g.face, 0, topo0));
  std::vector<std::uint32_t> path;
  ASSERT_TRUE(find_mouth_line(g.face, 0, topo0, &path).ok());
  // The mouth row, left corner (x = +1) to right corner (x = -1).
  ASSERT_EQ(path.size(), 11u);
  for (size_t k = 0; k < path.size(); ++k)
    EXPECT_EQ(path[k], topo0.canon(static_cast<std::uint32_t>(g.index[15 - k][kMid]))) << k;

  std::string note;
  ASSERT_TRUE(open_closed_mouth(&g.face, &note).ok());
  std::printf("grid: %s\n", note.c_str());
  EXPECT_NE(note.find("mouth closed in the mesh: cut along 10 edges"), std::string::npos) << note;
  const Mesh& m = g.face.meshes[0];
  // 9 interior path vertices, one of them (x = 0) on the seam: 10 copies.
  ASSERT_EQ(m.positions.size(), before.positions.size() + 10);
  ASSERT_EQ(m.uvs.size(), m.positions.size());
  ASSERT_EQ(m.normals.size(), m.positions.size());
  ASSERT_EQ(m.triangles.size(), before.triangles.size());
  const float gap = static_cast<float>(kMouthCutGap * 2.0);  // mouth width 2
  // Copies: an original's position moved down by the gap, its UV and normal.
  for (size_t v = before.positions.size(); v < m.positions.size(); ++v) {
    bool found = false;
    for (size_t o = 0; o < before.positions.size() && !found; ++o)
      found = m.positions[v] == before.positions[o] - glm::vec3(0, gap, 0) && m.uvs[v] == before.uvs[o] &&
              m.normals[v] == before.normals[o];
    EXPECT_TRUE(found) << "copy " << v;
  }
  // Each triangle keeps its side: vertices on the mouth row (y = 0, between the
  // corners) are used only by triangles above it, the lower copies (y = -gap)
  // only by triangles below it.
  for (const glm::uvec3& t : m.triangles) {
    const float cy = (m.positions[t.x].y + m.positions[t.y].y + m.positions[t.z].y) / 3.0f;
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 p = m.positions[t[k]];
      if (std::abs(p.x) > 0.9f) continue;  // corners and beyond: shared
      if (p.y == 0.0f) {
        EXPECT_GT(cy, 0.0f);
      }
      if (p.y == -gap) {
        EXPECT_LT(cy, 0.0f);
      }
    }
  }
  // The FPs: upper lip on the row, lower lip on the copies, corners unchanged.
  auto vertex = [&](FpId id) { return g.face.fps[fp_dense_index(id)]->vertex; };
  for (auto [up, low] : {std::pair<FpId, FpId>{{2, 2}, {2, 3}}, {{2, 6}, {2, 8}}, {{2, 7}, {2, 9}}}) {
    EXPECT_NE(vertex(up), vertex(low)) << to_string(up);
    EXPECT_EQ(g.face.fp_position(up), before.positions[static_cast<size_t>(vertex(up))]);
    EXPECT_EQ(g.face.fp_position(low), g.face.fp_position(up) - glm::vec3(0, gap, 0)) << to_string(low);
    EXPECT_EQ(g.face.fp_position(low), m.positions[static_cast<size_t>(vertex(low))]);
  }
  EXPECT_EQ(vertex({2, 4}), g.index[15][kMid]);
  EXPECT_EQ(vertex({2, 5}), g.index[5][kMid]);
  EXPECT_EQ(vertex({8, 2}), g.index[10][kMid - 2]);
  // The mesh now has a mouth opening: a closed boundary loop of 20 edges
  // through both corners (besides the sheet's outer border).
  MeshTopology topo;
  ASSERT_TRUE(build_topology(m, &topo).ok());
  const BoundaryLoop* loop = loop_through(topo, static_cast<std::uint32_t>(g.index[15][kMid]));
  ASSERT_NE(loop, nullptr);
  EXPECT_TRUE(loop->closed);
  EXPECT_EQ(loop->vertices.size(), 20u);
  EXPECT_EQ(loop_through(topo, static_cast<std::uint32_t>(g.index[5][kMid])), loop);
  EXPECT_EQ(loop_through(topo, static_cast<std::uint32_t>(vertex({2, 3}))), loop);
  EXPECT_EQ(topo.boundary_loops.size(), 2u);
  EXPECT_TRUE(topo.nonmanifold_edges.empty());
  EXPECT_TRUE(topo.degenerate_triangles.empty());
  double row = 0.0;  // the mouth row's length, corner to corner (the sheet is curved)
  for (int i = 5; i < 15; ++i)
    row += glm::length(before.positions[static_cast<size_t>(g.index[i + 1][kMid])] -
                       before.positions[static_cast<size_t>(g.index[i][kMid])]);
  EXPECT_NEAR(loop_length(m, *loop), 2.0 * row, 1e-3);  // both lips

  // Open now: a second call does nothing.
  const Mesh cut = m;
  ASSERT_TRUE(open_closed_mouth(&g.face, &note).ok());
  EXPECT_TRUE(note.empty()) << note;
  EXPECT_EQ(g.face.meshes[0].positions, cut.positions);
  EXPECT_EQ(g.face.meshes[0].triangles, cut.triangles);
}

TEST(MouthCut, GridWithoutSeamMovesNothingButTheLowerSide) {
  Grid g = make_grid(/*with_seam=*/false);
  const Mesh before = g.face.meshes[0];
  std::string note;
  ASSERT_TRUE(open_closed_mouth(&g.face, &note).ok());
  const Mesh& m = g.face.meshes[0];
  ASSERT_EQ(m.positions.size(), before.positions.size() + 9);
  // Originals keep their positions; triangles above the mouth are unchanged.
  for (size_t v = 0; v < before.positions.size(); ++v) EXPECT_EQ(m.positions[v], before.positions[v]);
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const glm::uvec3& o = before.triangles[t];
    const float cy = (before.positions[o.x].y + before.positions[o.y].y + before.positions[o.z].y) / 3.0f;
    if (cy > 0.0f) {
      EXPECT_EQ(m.triangles[t], o);
    }
  }
}

// A mouth-row vertex 0.1 (5% of the mouth width) above the FP mouth line is
// pulled down to kMouthLineTolerance x the width above it; the others stay.
TEST(MouthCut, MouthLineVerticesArePulledToTheFpLine) {
  Grid g = make_grid();
  Mesh& m0 = g.face.meshes[0];
  const int bumped = g.index[8][kMid];
  m0.positions[static_cast<size_t>(bumped)].y += 0.1f;
  compute_normals(m0);
  const Mesh before = m0;
  std::string note;
  ASSERT_TRUE(open_closed_mouth(&g.face, &note).ok());
  std::printf("bumped grid: %s\n", note.c_str());
  EXPECT_NE(note.find("1 mouth-line vertices pulled"), std::string::npos) << note;
  const Mesh& m = g.face.meshes[0];
  const float tol = static_cast<float>(kMouthLineTolerance * 2.0), gap = static_cast<float>(kMouthCutGap * 2.0);
  EXPECT_FLOAT_EQ(m.positions[static_cast<size_t>(bumped)].y, tol);
  int lower_copies = 0;
  for (size_t v = before.positions.size(); v < m.positions.size(); ++v)
    if (m.positions[v].x == before.positions[static_cast<size_t>(bumped)].x) {
      EXPECT_FLOAT_EQ(m.positions[v].y, tol - gap);
      ++lower_copies;
    }
  EXPECT_EQ(lower_copies, 1);
  for (size_t v = 0; v < before.positions.size(); ++v)
    if (static_cast<int>(v) != bumped) {
      EXPECT_EQ(m.positions[v], before.positions[v]) << v;
    }
}

TEST(MouthCut, OpenMouthsAndMissingPointsAreLeftAlone) {
  // A real opening: the quads between rows kMid and kMid + 1 removed between the
  // corners, the upper inner-lip FPs on the upper row, the lower ones on the lower row.
  Grid g = make_grid();
  Mesh& m = g.face.meshes[0];
  std::vector<glm::uvec3> kept;
  for (const glm::uvec3& t : m.triangles) {
    const glm::vec3 c = (m.positions[t.x] + m.positions[t.y] + m.positions[t.z]) / 3.0f;
    if (c.y > 0.0f && c.y < 0.2f && std::abs(c.x) < 0.95f) continue;
    kept.push_back(t);
  }
  m.triangles = kept;
  for (auto [id, col] : {std::pair<FpId, int>{{2, 2}, 10}, {{2, 6}, 13}, {{2, 7}, 7}}) {
    FeaturePoint up = *g.face.fps[fp_dense_index(id)];
    up.vertex = g.index[col][kMid + 1];
    up.position = m.positions[static_cast<size_t>(up.vertex)];
    g.face.set_fp(id, up);
  }
  const Mesh before = m;
  std::string note = "x";
  ASSERT_TRUE(open_closed_mouth(&g.face, &note).ok());
  EXPECT_TRUE(note.empty()) << note;
  EXPECT_EQ(g.face.meshes[0].positions, before.positions);

  Grid h = make_grid();
  h.face.fps[fp_dense_index({2, 4})].reset();
  h.face.fps[fp_dense_index({8, 3})].reset();
  const size_t n = h.face.meshes[0].positions.size();
  ASSERT_TRUE(open_closed_mouth(&h.face, &note).ok());
  EXPECT_TRUE(note.empty()) << note;
  EXPECT_EQ(h.face.meshes[0].positions.size(), n);
}

TEST(MouthCut, CutsAlongTheBorderAreRefused) {
  Grid g = make_grid();
  Mesh& m = g.face.meshes[0];
  MeshTopology topo;
  ASSERT_TRUE(build_topology(m, &topo).ok());
  std::vector<std::uint32_t> path;
  for (int i = 15; i >= 5; --i) path.push_back(topo.canon(static_cast<std::uint32_t>(g.index[i][0])));
  const Mesh before = m;
  PathCut cut;
  const Status s = cut_along_path(&m, topo, path, glm::vec3(0, -0.01f, 0), &cut);
  EXPECT_EQ(s.code, Errc::kInvalidMesh) << s.message;
  EXPECT_NE(s.message.find("border"), std::string::npos) << s.message;
  EXPECT_EQ(m.positions, before.positions);
  EXPECT_EQ(m.triangles, before.triangles);
}

// cgal-head: loaded through load_face, as every command and the evaluation do.
struct CgalHead {
  Face face;
  std::vector<std::string> warnings;
  bool ok = false;
};

const CgalHead& cgal_head() {
  static CgalHead h = [] {
    CgalHead r;
    r.ok = eval::load_sample_face(test::source_dir(), "cgal-head", &r.face, &r.warnings).ok();
    return r;
  }();
  return h;
}

bool mouth_is_open(const Face& face, std::string* why) {
  const int skin = face.find_mesh(MeshRole::kSkin);
  MeshTopology topo;
  Fapu fapu;
  FaceRegions regions;
  if (!build_topology(face.meshes[skin], &topo).ok() || !compute_fapu(face.fp_lookup(), &fapu).ok() ||
      !compute_face_regions(face, skin, topo, fapu, &regions).ok()) {
    *why = "no topology/FAPU/regions";
    return false;
  }
  const std::uint32_t v22 = static_cast<std::uint32_t>(face.fps[fp_dense_index({2, 2})]->vertex);
  const std::uint32_t v23 = static_cast<std::uint32_t>(face.fps[fp_dense_index({2, 3})]->vertex);
  if (topo.canon(v22) == topo.canon(v23)) *why = "2.2 and 2.3 share a vertex";
  else if (regions.mouth_loop < 0) *why = "no mouth loop";
  else if (topo.loop_of_vertex(v22) != regions.mouth_loop || topo.loop_of_vertex(v23) != regions.mouth_loop)
    *why = "2.2/2.3 not on the mouth loop";
  else return true;
  return false;
}

TEST(MouthCut, CgalHeadIsCutWhenLoaded) {
  const CgalHead& h = cgal_head();
  ASSERT_TRUE(h.ok) << "samples/faces/cgal-head.glb (committed) does not load";
  bool noted = false;
  for (const std::string& w : h.warnings) noted = noted || w.find("mouth closed in the mesh: cut along") != std::string::npos;
  EXPECT_TRUE(noted);
  std::string why;
  EXPECT_TRUE(mouth_is_open(h.face, &why)) << why;
  // Read without load_face: the same mesh plus the copies.
  Face raw;
  ASSERT_TRUE(player::read_gltf_face((test::source_dir() / "samples/faces/cgal-head.glb").string(), &raw, nullptr).ok());
  const size_t n_raw = raw.meshes[0].positions.size();
  EXPECT_GT(h.face.meshes[0].positions.size(), n_raw);
  EXPECT_LT(h.face.meshes[0].positions.size(), n_raw + 60);
  EXPECT_EQ(h.face.meshes[0].triangles.size(), raw.meshes[0].triangles.size());
  // The other sample faces have open mouths: nothing to cut.
  for (const char* name : {"song", "mediapipe"}) {
    const auto path = test::source_dir() / "samples/faces" / (std::string(name) + ".glb");
    Face f;
    std::vector<std::string> warnings;
    ASSERT_TRUE(player::load_face(path.string(), player::FaceLoadOptions{}, &f, &warnings).ok());
    for (const std::string& w : warnings) EXPECT_EQ(w.find("mouth closed"), std::string::npos) << name << ": " << w;
  }
}

TEST(MouthCut, CgalHeadKeepsTheCutThroughGltfAndVariants) {
  const CgalHead& h = cgal_head();
  ASSERT_TRUE(h.ok) << "samples/faces/cgal-head.glb (committed) does not load";
  // glTF round trip: the copies stay apart, the reload needs no second cut.
  const auto out = std::filesystem::temp_directory_path() / "fba_test_mouth_cut.glb";
  ASSERT_TRUE(player::write_gltf_face(h.face, out.string()).ok());
  Face again;
  std::vector<std::string> warnings;
  ASSERT_TRUE(player::load_face(out.string(), player::FaceLoadOptions{}, &again, &warnings).ok());
  std::filesystem::remove(out);
  for (const std::string& w : warnings) EXPECT_EQ(w.find("mouth closed"), std::string::npos) << w;
  EXPECT_EQ(again.meshes[0].positions.size(), h.face.meshes[0].positions.size());
  std::string why;
  EXPECT_TRUE(mouth_is_open(again, &why)) << why;
  // Variants (remeshed into each vertex class, one shape change each).
  std::vector<FaceVariant> variants;
  ASSERT_TRUE(make_face_variants(h.face, 2, 7, ShapeChangeOptions{}, &variants).ok());
  ASSERT_EQ(variants.size(), 6u);
  for (const FaceVariant& v : variants) EXPECT_TRUE(mouth_is_open(v.face, &why)) << v.name << ": " << why;
}

// MediaPipe's canonical mesh as shipped (no sidecar): the lips have their own
// vertices, bridged by triangles across the mouth; those are removed.
TEST(MouthCut, BridgedMouthLosesItsBridges) {
  FBA_REQUIRE_SHARED();
  Face face;
  ASSERT_TRUE(test::load_mediapipe(&face, /*open=*/false));
  std::string why;
  EXPECT_FALSE(mouth_is_open(face, &why));
  const size_t n = face.meshes[0].triangles.size(), nv = face.meshes[0].positions.size();
  std::string note;
  ASSERT_TRUE(open_closed_mouth(&face, &note).ok());
  std::printf("mediapipe closed: %s\n", note.c_str());
  EXPECT_NE(note.find("removed"), std::string::npos) << note;
  EXPECT_LT(face.meshes[0].triangles.size(), n);
  EXPECT_GT(face.meshes[0].triangles.size(), n - 40);
  EXPECT_EQ(face.meshes[0].positions.size(), nv);
  EXPECT_TRUE(mouth_is_open(face, &why)) << why;
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig).ok());
  EXPECT_EQ(rig.jaw.contour_source, ContourSource::kBoundaryWalk);
}

TEST(MouthCut, CgalHeadJawOpensWithoutFlipsAndLeavesTheUpperLip) {
  const CgalHead& h = cgal_head();
  ASSERT_TRUE(h.ok) << "samples/faces/cgal-head.glb (committed) does not load";
  Rig rig;
  ASSERT_TRUE(build_rig(h.face, RigOptions{}, &rig).ok());
  EXPECT_EQ(rig.jaw.contour_source, ContourSource::kBoundaryWalk);
  const int skin = h.face.find_mesh(MeshRole::kSkin);
  RigFrame frame = make_frame(rig);
  for (int v : {150, 400, 1000}) {  // open_jaw, MNS
    FapValues values;
    values.set(3, v);
    animate(rig, values, &frame);
    EXPECT_EQ(count_flipped_triangles(rig.neutral[skin], frame.positions[skin], h.face.meshes[skin].triangles), 0) << v;
    const double drop = v * rig.fapu.mns();
    // The upper lip stays, but for the jaw's corner fade (jaw.h: within 0.3 MW0
    // of 8.3/8.4 every vertex moves up to halfway).
    int upper_moved = 0, upper = 0;
    for (size_t k = 0; k < rig.neutral[skin].size(); ++k) {
      if (rig.regions.label[k] != Region::kUpperLip) continue;
      if (glm::length(rig.neutral[skin][k] - h.face.fp_position({8, 3})) < 0.3 * rig.fapu.mw0 ||
          glm::length(rig.neutral[skin][k] - h.face.fp_position({8, 4})) < 0.3 * rig.fapu.mw0)
        continue;
      ++upper;
      if (glm::length(frame.positions[skin][k] - rig.neutral[skin][k]) > 0.02 * drop) ++upper_moved;
    }
    EXPECT_GT(upper, 0);
    EXPECT_EQ(upper_moved, 0) << v;
    // The lips part at the middle: 2.3 drops by most of 2.1's drop, 2.2 stays.
    const auto p = [&](FpId id) {
      const FeaturePoint& fp = *h.face.fps[fp_dense_index(id)];
      return frame.positions[fp.mesh][fp.vertex] - rig.neutral[fp.mesh][fp.vertex];
    };
    EXPECT_LT(p({2, 3}).y, -0.5 * drop) << v;
    EXPECT_LT(glm::length(p({2, 2})), 1e-3 * drop) << v;
  }
}

}  // namespace
}  // namespace fba
