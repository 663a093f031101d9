// Face loading: every format, the sidecar FDPs, orientation, and every bad-input case.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "player/io/fdp_json.h"
#include "player/io/xface_fdp.h"
#include "fba/face/face_check.h"
#include "player/io/face_io.h"
#include "player/io/gltf_face.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

namespace fs = std::filesystem;
using player::FaceLoadOptions;
using player::load_face;

fs::path temp_dir() {
  const fs::path d = fs::path(FBA_BINARY_DIR) / "test_face_io_tmp";
  fs::create_directories(d);
  return d;
}

std::string write_file(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

// A small synthetic "face": a bumpy grid in the MPEG-4 frame with FPs at
// plausible places (eyes above nose, mouth below, left on +X).
Face synthetic_face() {
  Face f;
  f.name = "synthetic";
  Mesh m;
  m.name = "skin";
  m.role = MeshRole::kSkin;
  const int n = 21;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = -10.0f + i, y = -10.0f + j;
      m.positions.emplace_back(x, y, 5.0f - 0.02f * (x * x + y * y));
      m.uvs.emplace_back(i / float(n - 1), 1.0f - j / float(n - 1));
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const unsigned a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      m.triangles.emplace_back(a, b, c);
      m.triangles.emplace_back(a, c, d);
    }
  compute_normals(m);
  f.meshes.push_back(m);
  auto vid = [n](int x, int y) { return (y + 10) * n + (x + 10); };
  auto bind = [&](FpId id, int x, int y) {
    FeaturePoint fp;
    fp.mesh = 0;
    fp.vertex = vid(x, y);
    fp.position = f.meshes[0].positions[static_cast<size_t>(fp.vertex)];
    f.set_fp(id, fp);
  };
  bind({3, 5}, 3, 4);
  bind({3, 6}, -3, 4);
  bind({3, 1}, 3, 5);
  bind({3, 3}, 3, 3);
  bind({3, 2}, -3, 5);
  bind({3, 4}, -3, 3);
  bind({9, 15}, 0, -1);
  bind({2, 2}, 0, -3);
  bind({8, 3}, 2, -3);
  bind({8, 4}, -2, -3);
  FeaturePoint pivot;
  pivot.position = glm::vec3(0.0f, -6.0f, -4.0f);
  f.set_fp({7, 1}, pivot);
  Image tex;
  tex.width = 2;
  tex.height = 2;
  tex.rgba = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
  f.textures.push_back(tex);
  f.meshes[0].texture = 0;
  return f;
}

TEST(FaceIo, GlbRoundTripKeepsMeshesRolesFpsAndTextures) {
  Face f = synthetic_face();
  Mesh eye;
  eye.name = "eye_left_ball";
  eye.role = MeshRole::kEyeLeft;
  eye.positions = {{3, 4, 5}, {4, 4, 5}, {3, 5, 5}};
  eye.triangles = {{0, 1, 2}};
  f.meshes.push_back(eye);
  Mesh brow = eye;
  brow.name = "brow";
  brow.role = MeshRole::kOther;
  brow.follows = Attachment::kSkin;
  f.meshes.push_back(brow);
  const std::string path = (temp_dir() / "roundtrip.glb").string();
  ASSERT_TRUE(player::write_gltf_face(f, path).ok());
  Face g;
  const Status st = load_face(path, FaceLoadOptions{}, &g);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(g.meshes.size(), 3u);
  EXPECT_EQ(g.meshes[0].role, MeshRole::kSkin);
  EXPECT_EQ(g.meshes[1].role, MeshRole::kEyeLeft);
  EXPECT_EQ(g.meshes[2].role, MeshRole::kOther);
  EXPECT_EQ(g.meshes[2].follows, Attachment::kSkin);
  EXPECT_EQ(g.meshes[0].positions.size(), f.meshes[0].positions.size());
  EXPECT_EQ(g.meshes[0].triangles, f.meshes[0].triangles);
  ASSERT_EQ(g.textures.size(), 1u);
  EXPECT_EQ(g.textures[0].rgba, f.textures[0].rgba);
  EXPECT_EQ(g.meshes[0].texture, 0);
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    ASSERT_EQ(f.fps[d].has_value(), g.fps[d].has_value()) << to_string(fp_from_dense_index(d));
    if (!f.fps[d]) continue;
    EXPECT_EQ(f.fps[d]->mesh, g.fps[d]->mesh);
    EXPECT_EQ(f.fps[d]->vertex, g.fps[d]->vertex);
    EXPECT_FLOAT_EQ(f.fps[d]->position.x, g.fps[d]->position.x);
    EXPECT_FLOAT_EQ(f.fps[d]->position.z, g.fps[d]->position.z);
  }
  // Also as .gltf text.
  const std::string text_path = (temp_dir() / "roundtrip.gltf").string();
  player::GltfWriteOptions wo;
  wo.binary = false;
  ASSERT_TRUE(player::write_gltf_face(f, text_path, wo).ok());
  Face h;
  ASSERT_TRUE(load_face(text_path, FaceLoadOptions{}, &h).ok());
  EXPECT_TRUE(h.has_fp({7, 1}));
  EXPECT_EQ(h.fps[fp_dense_index({7, 1})]->mesh, -1);
}

TEST(FaceIo, GltfNodeTransformsAreApplied) {
  // One triangle, node translated by (10, 0, 0) and scaled by 2 under a parent rotated 180 deg about Y.
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::uint16_t idx[4] = {0, 1, 2, 0};
  std::string bin(reinterpret_cast<const char*>(pos), sizeof pos);
  bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
  write_file("tri.bin", bin);
  const std::string gltf = R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"rotation": [0, 1, 0, 0], "children": [1]}, {"translation": [10, 0, 0], "scale": [2, 2, 2], "mesh": 0}],
    "meshes": [{"name": "head", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}],
                "extras": {"mpeg4": {"role": "skin", "feature_points": {"9.3": 1}}}}],
    "buffers": [{"uri": "tri.bin", "byteLength": 44}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
                  {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]
  })";
  const std::string path = write_file("tri.gltf", gltf);
  FaceLoadOptions o;
  o.check = false;
  Face f;
  const Status st = load_face(path, o, &f);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(f.meshes.size(), 1u);
  // Rotation by 180 deg about Y maps (x, y, z) -> (-x, y, -z): vertex 1 (1,0,0) -> 2*(1,0,0)+(10,0,0) = (12,0,0) -> (-12,0,0).
  EXPECT_NEAR(f.meshes[0].positions[1].x, -12.0f, 1e-4);
  EXPECT_NEAR(f.meshes[0].positions[2].y, 2.0f, 1e-4);
  ASSERT_TRUE(f.has_fp({9, 3}));
  EXPECT_NEAR(f.fp_position({9, 3}).x, -12.0f, 1e-4);
  // Rotation keeps handedness: winding unchanged.
  EXPECT_EQ(f.meshes[0].triangles[0], glm::uvec3(0, 1, 2));

  // An FP vertex beyond the primitive, and an accessor beyond its buffer view.
  std::string bad = gltf;
  bad.replace(bad.find("\"9.3\": 1"), 8, "\"9.3\": 99");
  const Status st_fp = load_face(write_file("badfp.gltf", bad), o, &f);
  EXPECT_EQ(st_fp.code, Errc::kOutOfRange) << st_fp.message;
  EXPECT_NE(st_fp.message.find("9.3: vertex 99 of 3"), std::string::npos) << st_fp.message;
  std::string big = gltf;
  big.replace(big.find("\"count\": 3, \"type\": \"VEC3\""), 10, "\"count\": 30");
  const Status st_acc = load_face(write_file("badacc.gltf", big), o, &f);
  EXPECT_EQ(st_acc.code, Errc::kSyntax) << st_acc.message;
  EXPECT_NE(st_acc.message.find("exceeds"), std::string::npos) << st_acc.message;
}

TEST(FaceIo, ObjWithSidecarJsonAndAxes) {
  // A face looking along -X with +Z up: the sidecar says so.
  std::string obj = "# test\n";
  const Face syn = synthetic_face();
  for (const glm::vec3& p : syn.meshes[0].positions) {
    // MPEG-4 (x, y, z) -> source: up = +z, front = -x, so source = (-z, -x, y)... solve:
    // new X = up x front; with up=(0,0,1), front=(-1,0,0): X_new = (0,-1,0) -> source y = -x.
    char line[96];
    std::snprintf(line, sizeof line, "v %g %g %g\n", -p.z, -p.x, p.y);
    obj += line;
  }
  for (const glm::uvec3& t : syn.meshes[0].triangles) obj += "f " + std::to_string(t.x + 1) + " " + std::to_string(t.y + 1) + " " + std::to_string(t.z + 1) + "\n";
  const std::string path = write_file("rot.obj", obj);
  std::string fps;
  for (int d = 0; d < kNumFeaturePoints; ++d)
    if (syn.fps[d] && syn.fps[d]->mesh >= 0)
      fps += (fps.empty() ? "" : ", ") + std::string("\"") + to_string(fp_from_dense_index(d)) + "\": " + std::to_string(syn.fps[d]->vertex);
  const std::string sidecar = write_file("rot.json", R"({"format": "fba-fdp", "version": 1, "up": "+z", "front": "-x",
      "meshes": {"rot": "skin"}, "feature_points": {)" + fps + R"(, "7.1": {"position": [4, 0, -6]}}})");
  FaceLoadOptions o;
  o.fdp_path = sidecar;
  Face f;
  std::vector<std::string> warnings;
  const Status st = load_face(path, o, &f, &warnings);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_NEAR(f.fp_position({3, 5}).x, 3.0f, 1e-4);
  EXPECT_NEAR(f.fp_position({3, 5}).y, 4.0f, 1e-4);
  EXPECT_NEAR(f.fp_position({7, 1}).x, 0.0f, 1e-4);  // source (4,0,-6): up z -> y=-6, front -x -> z=-4, x = -y = 0
  EXPECT_NEAR(f.fp_position({7, 1}).y, -6.0f, 1e-4);
  EXPECT_NEAR(f.fp_position({7, 1}).z, -4.0f, 1e-4);
  FaceReport r;
  ASSERT_TRUE(check_face(f, {}, &r).ok());
  EXPECT_NEAR(r.fapu.es0, 6.0, 1e-4);
  // Without the axes the same file is rejected, naming a point.
  FaceLoadOptions wrong = o;
  wrong.up = "+y";
  wrong.front = "+z";
  const Status bad = load_face(path, wrong, &f);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message.find("feature point"), std::string::npos) << bad.message;
}

TEST(FaceIo, VrmlTransformTextureCoordinatesAndXfaceFdp) {
  const std::string wrl = R"(#VRML V2.0 utf8
# a comment
DEF quad Transform {
  translation 1 2 3
  children [
    Shape {
      appearance Appearance { material Material { diffuseColor 1 0.5 0.25 } }
      geometry DEF quad-FACES IndexedFaceSet {
        coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0 ] }
        texCoord TextureCoordinate { point [ 0 0, 1 0, 1 1, 0 1, 0.5 0.5 ] }
        coordIndex [ 0, 1, 2, -1, 0, 2, 3, -1 ]
        texCoordIndex [ 0, 1, 2, -1, 4, 2, 3, -1 ]
      }
    }
  ]
}
DirectionalLight { direction 0 0 -1 }
)";
  const std::string path = write_file("quad.wrl", wrl);
  FaceLoadOptions o;
  o.check = false;
  Face f;
  std::vector<std::string> warnings;
  const Status st = load_face(path, o, &f, &warnings);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(f.meshes.size(), 1u);
  const Mesh& m = f.meshes[0];
  EXPECT_EQ(m.name, "quad");
  EXPECT_EQ(m.positions.size(), 5u);  // point 0 used with two UVs: one duplicate
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_FLOAT_EQ(m.positions[2].x, 2.0f);
  EXPECT_FLOAT_EQ(m.positions[2].z, 3.0f);
  EXPECT_FLOAT_EQ(m.uvs[2].y, 0.0f);  // VRML t = 1 -> top of the image
  EXPECT_FLOAT_EQ(m.base_color.g, 0.5f);
  bool skipped_light = false;
  for (const auto& w : warnings) skipped_light |= w.find("DirectionalLight") != std::string::npos;
  EXPECT_TRUE(skipped_light);

  player::FdpSidecar x;
  const Status xs = player::parse_xface_fdp(R"(<?xml version="1.0"?><!-- c --><xfdp><head>
      <fapu ES0="35.3" IRISD0="5.6" ENS0="25.5" MNS0="13.9" MW0="24.9" /></head>
      <fdp name="9.3" index="2" affects="quad-FACES"><indices>1 2</indices><influence weight="0.1" fap="3" type="RaisedCosInfluenceSph" /></fdp>
      </xfdp>)", "t.fdp", &x);
  ASSERT_TRUE(xs.ok()) << xs.message;
  ASSERT_TRUE(x.stated_fapu.has_value());
  EXPECT_DOUBLE_EQ(x.stated_fapu->es0, 35.3);
  ASSERT_EQ(x.points.size(), 1u);
  EXPECT_EQ(x.points[0].mesh, "quad");
  ASSERT_TRUE(player::apply_fdp(x, "t.fdp", &f, nullptr).ok());
  EXPECT_TRUE(f.has_fp({9, 3}));
}

TEST(FaceIo, OffReaderAndInsideOutFix) {
  // A tetrahedron wound inside out.
  const std::string off = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n";
  const std::string path = write_file("tet.off", off);
  FaceLoadOptions o;
  o.check = false;
  Face f;
  std::vector<std::string> w;
  ASSERT_TRUE(load_face(path, o, &f, &w).ok());
  ASSERT_EQ(f.meshes.size(), 1u);
  EXPECT_EQ(f.meshes[0].role, MeshRole::kSkin);  // the only mesh becomes the skin
  bool flipped = false;
  for (const auto& s : w) flipped |= s.find("inside out") != std::string::npos;
  EXPECT_TRUE(flipped);
  EXPECT_EQ(f.meshes[0].triangles[0], glm::uvec3(0, 2, 1));
}

struct BadCase {
  const char* name;
  const char* file;
  const char* text;
  Errc code;
  const char* message_part;
};

TEST(FaceIo, BadInputGivesClearErrors) {
  const BadCase cases[] = {
      {"broken glb", "broken.glb", "glTF\x02\x00\x00\x00garbage", Errc::kSyntax, "broken.glb"},
      {"broken gltf json", "broken.gltf", "{ \"asset\": ", Errc::kSyntax, "broken.gltf"},
      {"obj nan", "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", Errc::kSyntax, "nan.obj:2: bad vertex position"},
      {"obj index", "idx.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", Errc::kSyntax, "idx.obj:4: vertex index '9' out of range"},
      {"obj no faces", "empty.obj", "v 0 0 0\n", Errc::kInvalidMesh, "no faces"},
      {"off truncated", "trunc.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", Errc::kTruncated, "2 of 3 vertices"},
      {"off bad index", "badidx.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", Errc::kSyntax, "vertex 7 out of range"},
      {"vrml header", "nohdr.wrl", "Shape {}\n", Errc::kSyntax, "not a VRML 2.0 file"},
      {"vrml unbalanced", "unbal.wrl", "#VRML V2.0 utf8\nTransform { children [ Shape { geometry IndexedFaceSet {\n", Errc::kSyntax,
       "unbal.wrl:"},
      {"vrml coord index", "ci.wrl",
       "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] } coordIndex [0 1 5 -1] } }\n",
       Errc::kSyntax, "coordIndex 5 out of range"},
      {"unknown extension", "face.xyz", "x", Errc::kUnsupported, "unknown face format"},
  };
  for (const BadCase& c : cases) {
    const std::string path = write_file(c.file, std::string(c.text));
    Face f;
    FaceLoadOptions o;
    o.check = false;
    const Status st = load_face(path, o, &f);
    EXPECT_EQ(st.code, c.code) << c.name << ": " << st.message;
    EXPECT_NE(st.message.find(c.message_part), std::string::npos) << c.name << ": " << st.message;
  }
  Face f;
  const Status missing = load_face((temp_dir() / "does_not_exist.glb").string(), FaceLoadOptions{}, &f);
  EXPECT_EQ(missing.code, Errc::kIoError);
  EXPECT_NE(missing.message.find("does_not_exist.glb"), std::string::npos);
}

TEST(FaceIo, SidecarErrorsNameThePoint) {
  const std::string obj = write_file("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  struct Case {
    const char* json;
    Errc code;
    const char* part;
  };
  const Case cases[] = {
      {R"({"format": "fba-fdp", "version": 1, "feature_points": {"2.1": 9000}})", Errc::kOutOfRange, "2.1: vertex 9000 out of range"},
      {R"({"format": "fba-fdp", "version": 1, "feature_points": {"2.99": 1}})", Errc::kSyntax, "'2.99' is not a feature point"},
      {R"({"format": "fba-fdp", "version": 1, "feature_points": {"2.1": -1}})", Errc::kOutOfRange, "negative"},
      {R"({"format": "fba-fdp", "version": 1, "feature_points": {"2.1": {"mesh": "nope", "vertex": 0}}})", Errc::kInvalidArgument,
       "unknown mesh 'nope'"},
      {R"({"format": "fba-fdp", "version": 1, "colour": 1})", Errc::kSyntax, "unknown key 'colour'"},
      {R"({"format": "fba-fdp", "version": 1, "up": "+q"})", Errc::kSyntax, "'+q'"},
      {"{\"format\": \"fba-fdp\",\n \"version\": 1,\n \"feature_points\": {", Errc::kSyntax, "side.json:3"},
      {R"({"version": 1})", Errc::kSyntax, "missing \"format\""},
  };
  for (const Case& c : cases) {
    const std::string side = write_file("side.json", c.json);
    FaceLoadOptions o;
    o.fdp_path = side;
    o.check = false;
    Face f;
    const Status st = load_face(obj, o, &f);
    EXPECT_EQ(st.code, c.code) << c.json << ": " << st.message;
    EXPECT_NE(st.message.find(c.part), std::string::npos) << c.json << ": " << st.message;
  }
  player::FdpSidecar x;
  EXPECT_EQ(player::parse_xface_fdp("<xfdp><fdp name=\"12.1\" index=\"3\"/></xfdp>", "a.fdp", &x).code, Errc::kSyntax);
  EXPECT_EQ(player::parse_xface_fdp("<xfdp><fdp name=\"2.1\" index=\"-3\"/></xfdp>", "a.fdp", &x).code, Errc::kOutOfRange);
  EXPECT_EQ(player::parse_xface_fdp("<xfdp><head>", "a.fdp", &x).code, Errc::kTruncated);
  EXPECT_EQ(player::parse_xface_fdp("<other/>", "a.fdp", &x).code, Errc::kSyntax);
  const Status un = player::parse_xface_fdp("<xfdp>\n<fdp name=\"2.1 index=\"3\"/></xfdp>", "a.fdp", &x);
  EXPECT_EQ(un.code, Errc::kSyntax);
  EXPECT_NE(un.message.find("a.fdp:2:"), std::string::npos) << un.message;
}

TEST(FaceCheck, RejectsImplausibleFaces) {
  {  // No FAPU points.
    Face f = synthetic_face();
    f.fps[fp_dense_index({9, 15})].reset();
    const Status st = check_face(f, {}, nullptr);
    EXPECT_EQ(st.code, Errc::kMissingFeaturePoint);
    EXPECT_NE(st.message.find("9.15"), std::string::npos) << st.message;
  }
  {  // Mirrored: left and right swapped.
    Face f = synthetic_face();
    for (Mesh& m : f.meshes)
      for (glm::vec3& p : m.positions) p.x = -p.x;
    for (auto& fp : f.fps)
      if (fp) fp->position.x = -fp->position.x;
    const Status st = check_face(f, {}, nullptr);
    EXPECT_EQ(st.code, Errc::kInvalidMesh);
    EXPECT_NE(st.message.find("left"), std::string::npos) << st.message;
  }
  {  // Upside down (eyes below the nose).
    Face f = synthetic_face();
    for (auto& fp : f.fps)
      if (fp) fp->position.y = -fp->position.y;
    const Status st = check_face(f, {}, nullptr);
    EXPECT_EQ(st.code, Errc::kInvalidMesh);
    EXPECT_NE(st.message.find("3.5"), std::string::npos) << st.message;
  }
  {  // NaN vertex.
    Face f = synthetic_face();
    f.meshes[0].positions[7].y = std::numeric_limits<float>::quiet_NaN();
    const Status st = check_face(f, {}, nullptr);
    EXPECT_EQ(st.code, Errc::kInvalidMesh);
    EXPECT_NE(st.message.find("vertex 7 is not finite"), std::string::npos) << st.message;
  }
  {  // FP vertex out of range.
    Face f = synthetic_face();
    f.fps[fp_dense_index({2, 2})]->vertex = 100000;
    const Status st = check_face(f, {}, nullptr);
    EXPECT_EQ(st.code, Errc::kOutOfRange);
    EXPECT_NE(st.message.find("2.2"), std::string::npos) << st.message;
  }
  {  // Non-manifold skin: a third triangle on an edge.
    Face f = synthetic_face();
    f.meshes[0].positions.push_back({0, 0, -3});
    f.meshes[0].triangles.push_back({22, 44, static_cast<unsigned>(f.meshes[0].positions.size() - 1)});  // interior diagonal 22-44
    f.meshes[0].uvs.push_back({0, 0});
    f.meshes[0].normals.push_back({0, 0, 1});
    const Status st = check_face(f, {}, nullptr);
    EXPECT_EQ(st.code, Errc::kInvalidMesh);
    EXPECT_NE(st.message.find("non-manifold"), std::string::npos) << st.message;
  }
  {  // Fully degenerate skin.
    Face f = synthetic_face();
    for (glm::vec3& p : f.meshes[0].positions) p = glm::vec3(1, 2, 3);
    const Status st = check_face(f, {}, nullptr);
    EXPECT_EQ(st.code, Errc::kInvalidMesh);
    EXPECT_NE(st.message.find("degenerate"), std::string::npos) << st.message;
  }
  {  // No skin.
    Face f = synthetic_face();
    f.meshes[0].role = MeshRole::kOther;
    EXPECT_EQ(check_face(f, {}, nullptr).code, Errc::kInvalidMesh);
  }
  {  // The good one passes and gives the FAPU.
    FaceReport r;
    ASSERT_TRUE(check_face(synthetic_face(), {}, &r).ok());
    EXPECT_DOUBLE_EQ(r.fapu.es0, 6.0);
    EXPECT_DOUBLE_EQ(r.fapu.mw0, 4.0);
    EXPECT_DOUBLE_EQ(r.fapu.mns0, 2.0);
  }
}

TEST(FaceIo, SongVrmlWithXfaceFdp) {
  FBA_REQUIRE_SHARED();
  const fs::path dir = test::shared_dir() / "data/faces/song";
  FaceLoadOptions o;
  o.fdp_path = (dir / "song.fdp").string();
  o.require_fapu = false;  // song.fdp lacks 9.15
  Face f;
  std::vector<std::string> w;
  const Status st = load_face((dir / "song.WRL").string(), o, &f, &w);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(f.meshes.size(), 10u);
  const int skin = f.find_mesh(MeshRole::kSkin);
  ASSERT_GE(skin, 0);
  EXPECT_EQ(f.meshes[static_cast<size_t>(skin)].name, "song_head");
  EXPECT_GE(f.find_mesh(MeshRole::kEyeLeft), 0);
  EXPECT_GE(f.find_mesh(MeshRole::kTongue), 0);
  EXPECT_GE(f.find_mesh(MeshRole::kTeethLower), 0);
  EXPECT_EQ(f.textures.size(), 8u);
  // Xface binds 2.1 on the skin and on the lower teeth: the skin wins.
  ASSERT_TRUE(f.has_fp({2, 1}));
  EXPECT_EQ(f.fps[fp_dense_index({2, 1})]->mesh, skin);
  EXPECT_EQ(f.fps[fp_dense_index({2, 1})]->vertex, 23);
  EXPECT_EQ(f.fps[fp_dense_index({3, 5})]->mesh, f.find_mesh(MeshRole::kEyeLeft));
  EXPECT_EQ(f.fps[fp_dense_index({6, 1})]->mesh, f.find_mesh(MeshRole::kTongue));
}

}  // namespace
}  // namespace fba
