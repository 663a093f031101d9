// glTF export: the file, read back with tinygltf and evaluated here
// independently of fba's rig code (morph targets, then the skin, from the
// file's own accessors, nodes and animation samplers), must give the player's
// positions (fba::animate) at every key: max error < 1e-4 ES0. Also names,
// sparse targets, resampling, the baked and rig-only variants, bad input,
// atomic output, the CLI, and the Khronos glTF Validator when it is installed.
#include <gtest/gtest.h>

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include "fba/mapping/animate.h"
#include "fba/eval/fap_fidelity.h"
#include "fba/mapping/build_rig.h"
#include "fba/mapping/fap_mapping.h"
#include "fba/standard/fap_table.h"
#include "fba/rig/rig.h"
#include "player/gltf/gltf_export.h"
#include "player/io/gltf_face.h"
#include "player/playback/playback.h"
#include "tests/support/rig_test_faces.h"
#include "tests/support/shared_data.h"
#include "tests/support/cli_run.h"

namespace fba {
namespace {

namespace fs = std::filesystem;
namespace tg = tinygltf;
using player::ExportAnimation;
using player::ExportOptions;

// --- An independent glTF evaluator (spec §3.6, §3.7.2, §3.7.3, §3.11) -------

bool skip_images(tg::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

bool parse_gltf(const std::vector<std::uint8_t>& bytes, bool binary, tg::Model* model, std::string* err) {
  tg::TinyGLTF loader;
  loader.SetImageLoader(skip_images, nullptr);
  std::string warn;
  if (binary)
    return loader.LoadBinaryFromMemory(model, err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), "");
  return loader.LoadASCIIFromString(model, err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                    static_cast<unsigned>(bytes.size()), "");
}

std::vector<std::uint8_t> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

int components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

// The exporter writes float and unsigned byte/short/int components only.
int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: ADD_FAILURE() << "component type " << component_type; return 0;
  }
}

// A component's value, decoded as the face reader decodes it (the bytes are
// the exporter's; the evaluation below is the test's own).
double read_component(const unsigned char* p, int component_type, bool normalized) {
  return player::gltf_component(p, component_type, normalized);
}

// Every element of an accessor as doubles (count × components), sparse applied.
std::vector<double> read_accessor(const tg::Model& m, int index) {
  const tg::Accessor& a = m.accessors.at(static_cast<size_t>(index));
  const int nc = components(a.type);
  const int cs = component_size(a.componentType);
  std::vector<double> out(a.count * static_cast<size_t>(nc), 0.0);
  if (a.bufferView >= 0) {
    const tg::BufferView& v = m.bufferViews.at(static_cast<size_t>(a.bufferView));
    const auto& buf = m.buffers.at(static_cast<size_t>(v.buffer)).data;
    const size_t stride = v.byteStride ? v.byteStride : static_cast<size_t>(nc * cs);
    const size_t base = v.byteOffset + a.byteOffset;
    EXPECT_LE(base + (a.count ? (a.count - 1) * stride + static_cast<size_t>(nc * cs) : 0), buf.size());
    for (size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < nc; ++c)
        out[i * static_cast<size_t>(nc) + static_cast<size_t>(c)] =
            read_component(buf.data() + base + i * stride + static_cast<size_t>(c * cs), a.componentType, a.normalized);
  }
  if (a.sparse.isSparse) {
    const tg::BufferView& iv = m.bufferViews.at(static_cast<size_t>(a.sparse.indices.bufferView));
    const tg::BufferView& vv = m.bufferViews.at(static_cast<size_t>(a.sparse.values.bufferView));
    const auto& ib = m.buffers.at(static_cast<size_t>(iv.buffer)).data;
    const auto& vb = m.buffers.at(static_cast<size_t>(vv.buffer)).data;
    const int ics = component_size(a.sparse.indices.componentType);
    for (int s = 0; s < a.sparse.count; ++s) {
      const size_t idx = static_cast<size_t>(read_component(
          ib.data() + iv.byteOffset + static_cast<size_t>(a.sparse.indices.byteOffset) + static_cast<size_t>(s * ics),
          a.sparse.indices.componentType, false));
      EXPECT_LT(idx, a.count);
      if (idx >= a.count) break;
      for (int c = 0; c < nc; ++c)
        out[idx * static_cast<size_t>(nc) + static_cast<size_t>(c)] = read_component(
            vb.data() + vv.byteOffset + static_cast<size_t>(a.sparse.values.byteOffset) +
                static_cast<size_t>((s * nc + c) * cs),
            a.componentType, a.normalized);
    }
  }
  return out;
}

struct NodeState {
  glm::dvec3 t{0.0};
  glm::dquat r{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 s{1.0};
  std::vector<double> weights;
};

// Node states at time t (seconds) of animation `anim` (-1: rest pose).
std::vector<NodeState> sample_nodes(const tg::Model& m, int anim, double time) {
  std::vector<NodeState> st(m.nodes.size());
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    const tg::Node& n = m.nodes[i];
    EXPECT_TRUE(n.matrix.empty()) << "node " << i << " uses a matrix";
    if (n.translation.size() == 3) st[i].t = {n.translation[0], n.translation[1], n.translation[2]};
    if (n.rotation.size() == 4) st[i].r = glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    if (n.scale.size() == 3) st[i].s = {n.scale[0], n.scale[1], n.scale[2]};
    if (!n.weights.empty())
      st[i].weights = n.weights;
    else if (n.mesh >= 0)
      st[i].weights = m.meshes[static_cast<size_t>(n.mesh)].weights;
  }
  if (anim < 0) return st;
  const tg::Animation& a = m.animations.at(static_cast<size_t>(anim));
  for (const tg::AnimationChannel& c : a.channels) {
    const tg::AnimationSampler& s = a.samplers.at(static_cast<size_t>(c.sampler));
    const std::vector<double> in = read_accessor(m, s.input);
    const std::vector<double> out = read_accessor(m, s.output);
    const size_t keys = in.size();
    const size_t width = out.size() / keys;
    size_t k0 = 0, k1 = 0;
    double u = 0.0;
    if (time <= in.front()) {
      k0 = k1 = 0;
    } else if (time >= in.back()) {
      k0 = k1 = keys - 1;
    } else {
      while (k0 + 1 < keys && in[k0 + 1] <= time) ++k0;
      k1 = std::min(k0 + 1, keys - 1);
      u = k1 == k0 ? 0.0 : (time - in[k0]) / (in[k1] - in[k0]);
    }
    EXPECT_TRUE(s.interpolation == "LINEAR" || s.interpolation == "STEP") << s.interpolation;
    if (s.interpolation == "STEP") u = 0.0;
    auto value = [&](size_t k, size_t i) { return out[k * width + i]; };
    NodeState& ns = st.at(static_cast<size_t>(c.target_node));
    if (c.target_path == "translation") {
      for (int i = 0; i < 3; ++i) ns.t[i] = value(k0, i) + u * (value(k1, i) - value(k0, i));
    } else if (c.target_path == "scale") {
      for (int i = 0; i < 3; ++i) ns.s[i] = value(k0, i) + u * (value(k1, i) - value(k0, i));
    } else if (c.target_path == "rotation") {
      const glm::dquat q0(value(k0, 3), value(k0, 0), value(k0, 1), value(k0, 2));
      const glm::dquat q1(value(k1, 3), value(k1, 0), value(k1, 1), value(k1, 2));
      ns.r = u == 0.0 ? q0 : glm::slerp(q0, q1, u);
    } else if (c.target_path == "weights") {
      ns.weights.resize(width);
      for (size_t i = 0; i < width; ++i) ns.weights[i] = value(k0, i) + u * (value(k1, i) - value(k0, i));
    } else {
      ADD_FAILURE() << "channel path " << c.target_path;
    }
  }
  return st;
}

glm::dmat4 local_matrix(const NodeState& s) {
  return glm::translate(glm::dmat4(1.0), s.t) * glm::mat4_cast(glm::normalize(s.r)) * glm::scale(glm::dmat4(1.0), s.s);
}

// Positions of every mesh node (node order), morph targets then skin (or the node's world matrix).
std::vector<std::vector<glm::dvec3>> evaluate_gltf(const tg::Model& m, int anim, double time) {
  const std::vector<NodeState> st = sample_nodes(m, anim, time);
  std::vector<int> parent(m.nodes.size(), -1);
  for (size_t i = 0; i < m.nodes.size(); ++i)
    for (int c : m.nodes[i].children) parent.at(static_cast<size_t>(c)) = static_cast<int>(i);
  std::vector<glm::dmat4> world(m.nodes.size());
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    glm::dmat4 w = local_matrix(st[i]);
    for (int p = parent[i]; p >= 0; p = parent[static_cast<size_t>(p)]) w = local_matrix(st[static_cast<size_t>(p)]) * w;
    world[i] = w;
  }
  std::vector<std::vector<glm::dvec3>> result;
  for (size_t ni = 0; ni < m.nodes.size(); ++ni) {
    const tg::Node& node = m.nodes[ni];
    if (node.mesh < 0) continue;
    const tg::Mesh& mesh = m.meshes.at(static_cast<size_t>(node.mesh));
    EXPECT_EQ(mesh.primitives.size(), 1u);
    const tg::Primitive& prim = mesh.primitives[0];
    const std::vector<double> base = read_accessor(m, prim.attributes.at("POSITION"));
    const size_t n = base.size() / 3;
    std::vector<glm::dvec3> p(n);
    for (size_t v = 0; v < n; ++v) p[v] = {base[3 * v], base[3 * v + 1], base[3 * v + 2]};
    const std::vector<double>& w = st[ni].weights;
    EXPECT_EQ(w.size(), prim.targets.size());
    for (size_t t = 0; t < prim.targets.size() && t < w.size(); ++t) {
      if (w[t] == 0.0) continue;
      const std::vector<double> d = read_accessor(m, prim.targets[t].at("POSITION"));
      for (size_t v = 0; v < n; ++v) p[v] += w[t] * glm::dvec3(d[3 * v], d[3 * v + 1], d[3 * v + 2]);
    }
    if (node.skin >= 0) {
      const tg::Skin& skin = m.skins.at(static_cast<size_t>(node.skin));
      const std::vector<double> ibm = read_accessor(m, skin.inverseBindMatrices);
      std::vector<glm::dmat4> joint(skin.joints.size());
      for (size_t j = 0; j < skin.joints.size(); ++j)
        joint[j] = world[static_cast<size_t>(skin.joints[j])] * glm::make_mat4(ibm.data() + 16 * j);
      const std::vector<double> jw = read_accessor(m, prim.attributes.at("WEIGHTS_0"));
      const std::vector<double> ji = read_accessor(m, prim.attributes.at("JOINTS_0"));
      for (size_t v = 0; v < n; ++v) {
        glm::dvec4 q(0.0);
        for (int s = 0; s < 4; ++s)
          q += jw[4 * v + static_cast<size_t>(s)] * (joint.at(static_cast<size_t>(ji[4 * v + static_cast<size_t>(s)])) *
                                                    glm::dvec4(p[v], 1.0));
        p[v] = glm::dvec3(q);
      }
    } else {
      for (glm::dvec3& x : p) x = glm::dvec3(world[ni] * glm::dvec4(x, 1.0));
    }
    result.push_back(std::move(p));
  }
  return result;
}

double max_error(const std::vector<std::vector<glm::dvec3>>& gltf, const MeshPositions& player) {
  EXPECT_EQ(gltf.size(), player.size());
  double e = 0.0;
  for (size_t m = 0; m < std::min(gltf.size(), player.size()); ++m) {
    EXPECT_EQ(gltf[m].size(), player[m].size());
    for (size_t v = 0; v < std::min(gltf[m].size(), player[m].size()); ++v)
      e = std::max(e, glm::length(gltf[m][v] - glm::dvec3(player[m][v])));
  }
  return e;
}

// --- Fixtures -----------------------------------------------------------------

struct RiggedFace {
  std::string name;
  Face face;
  Rig rig;
};

// The first face the rig tests have (the Song sample when present, else MediaPipe).
const RiggedFace* test_face() {
  static RiggedFace* face = [] {
    auto faces = test::rig_test_faces();
    for (auto& [name, f] : faces) {
      auto* r = new RiggedFace{name, std::move(f), Rig{}};
      if (build_rig(r->face, RigOptions{}, &r->rig).ok()) return r;
      delete r;
    }
    return static_cast<RiggedFace*>(nullptr);
  }();
  return face;
}

// The sample faces are committed: a face that does not load or build is a failure.
#define REQUIRE_FACE()                                                  \
  const RiggedFace* rf = test_face();                                   \
  ASSERT_NE(rf, nullptr) << "no sample face (samples/faces/*.glb) builds a rig"; \
  const Face& face = rf->face;                                          \
  const Rig& rig = rf->rig;                                             \
  (void)face;                                                          \
  (void)rig

// Exports with `opt` into *bytes and parses them back into *m.
::testing::AssertionResult export_and_parse(const Face& face, const Rig& rig, const ExportAnimation* anim,
                                            const ExportOptions& opt, std::vector<std::uint8_t>* bytes,
                                            tg::Model* m) {
  const Status s = player::export_gltf(face, rig, anim, opt, bytes);
  if (!s) return ::testing::AssertionFailure() << "export_gltf: " << s.message;
  std::string err;
  if (!parse_gltf(*bytes, opt.binary, m, &err)) return ::testing::AssertionFailure() << "tinygltf: " << err;
  return ::testing::AssertionSuccess();
}

// Random FAP values: distances within ±250 FAPU counts, angles within ±0.25 rad
// (all 66 low-level FAPs at once: joints and fields together). Seeded; printed.
std::vector<FapValues> random_values(unsigned seed, int frames) {
  std::printf("random FAP values: seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  std::vector<FapValues> out(static_cast<size_t>(frames));
  for (FapValues& v : out)
    for (int n = 3; n <= kNumFaps; ++n) {
      const FapInfo& info = fap_info(n);
      double x = dist(rng) * (info.unit == FapuKind::kAU ? 25000.0 : 250.0);
      if (info.unidirectional) x = std::abs(x);
      v.set(n, x);
    }
  return out;
}

ExportAnimation poses_of(const Rig& rig, const std::vector<FapValues>& values, double rate) {
  ExportAnimation a;
  a.name = "random";
  a.frame_rate = rate;
  RigFrame frame = make_frame(rig);
  for (const FapValues& v : values) {
    animate(rig, v, &frame);  // the pose as the player shows it (folds limited), like KeySampler
    a.poses.push_back(frame.pose);
  }
  return a;
}

// Compares the glTF at each key time with animate() of the key's values.
void expect_faithful(const tg::Model& m, const Rig& rig, const std::vector<FapValues>& key_values, double fps,
                     const char* what) {
  ASSERT_EQ(m.animations.size(), 1u) << what;
  const double tol = 1e-4 * rig.fapu.es0;
  // The input times of the file: every sampler shares one input accessor.
  const std::vector<double> times = read_accessor(m, m.animations[0].samplers.at(0).input);
  ASSERT_EQ(times.size(), key_values.size()) << what;
  RigFrame frame = make_frame(rig);
  double worst = 0.0;
  for (size_t k = 0; k < key_values.size(); ++k) {
    EXPECT_NEAR(times[k], double(k) / fps, 1e-6 * (1.0 + double(k) / fps)) << what << " key " << k;
    animate(rig, key_values[k], &frame);
    const double e = max_error(evaluate_gltf(m, 0, times[k]), frame.positions);
    worst = std::max(worst, e);
    EXPECT_LT(e, tol) << what << " key " << k;
  }
  std::printf("%s: %zu keys, max error %.3g model units = %.3g ES0 (limit 1e-4 ES0)\n", what, key_values.size(), worst,
              worst / rig.fapu.es0);
}

// Every morph weight the animation keys (all "weights" channels): min and max.
std::pair<double, double> weight_range(const tg::Model& m) {
  double lo = 0.0, hi = 0.0;
  bool any = false;
  for (const tg::Animation& a : m.animations)
    for (const tg::AnimationChannel& c : a.channels) {
      if (c.target_path != "weights") continue;
      for (double w : read_accessor(m, a.samplers.at(static_cast<size_t>(c.sampler)).output)) {
        lo = any ? std::min(lo, w) : w;
        hi = any ? std::max(hi, w) : w;
        any = true;
      }
    }
  return {lo, hi};
}

// Exported weights within [0, 1] at every key (Blender, Unity and ARKit-style
// rigs clamp there), and some key uses a target fully.
void expect_unit_weights(const tg::Model& m, const char* what) {
  const auto [lo, hi] = weight_range(m);
  std::printf("%s: morph weights in [%.9g, %.9g]\n", what, lo, hi);
  EXPECT_GE(lo, 0.0) << what;
  EXPECT_LE(hi, 1.0) << what;
  EXPECT_GT(hi, 0.1) << what << ": no target used";
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("fba_gltf_export_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// --- Tests -------------------------------------------------------------------------

TEST(GltfExport, SkinnedMatchesPlayerAtEveryKey) {
  REQUIRE_FACE();
  const std::vector<FapValues> values = random_values(20261213u, 12);
  const ExportAnimation anim = poses_of(rig, values, 25.0);
  std::vector<std::uint8_t> bytes;
  tg::Model m;
  ASSERT_TRUE(export_and_parse(face, rig, &anim, ExportOptions{}, &bytes, &m));
  expect_faithful(m, rig, values, 25.0, (rf->name + " skinned .glb").c_str());
  expect_unit_weights(m, (rf->name + " skinned .glb").c_str());
}

TEST(GltfExport, JsonGltfIsTheSameModel) {
  REQUIRE_FACE();
  const std::vector<FapValues> values = random_values(7u, 3);
  const ExportAnimation anim = poses_of(rig, values, 30.0);
  ExportOptions opt;
  opt.binary = false;
  std::vector<std::uint8_t> bytes;
  tg::Model m;
  ASSERT_TRUE(export_and_parse(face, rig, &anim, opt, &bytes, &m));
  ASSERT_GT(bytes.size(), 0u);
  EXPECT_EQ(bytes[0], '{');
  expect_faithful(m, rig, values, 30.0, (rf->name + " skinned .gltf").c_str());
}

TEST(GltfExport, BakedMatchesPlayerAndIsLarger) {
  REQUIRE_FACE();
  const std::vector<FapValues> values = random_values(99u, 6);
  const ExportAnimation anim = poses_of(rig, values, 25.0);
  ExportOptions baked;
  baked.baked = true;
  std::vector<std::uint8_t> bytes, skinned;
  tg::Model m;
  ASSERT_TRUE(export_and_parse(face, rig, &anim, baked, &bytes, &m));
  ASSERT_TRUE(player::export_gltf(face, rig, &anim, ExportOptions{}, &skinned).ok());
  EXPECT_TRUE(m.skins.empty());
  for (const tg::Node& n : m.nodes) EXPECT_EQ(n.skin, -1);
  expect_faithful(m, rig, values, 25.0, (rf->name + " baked").c_str());
  // Target names are the frames.
  const tg::Mesh& skin_mesh = m.meshes.at(static_cast<size_t>(rig.skin_mesh));
  ASSERT_TRUE(skin_mesh.extras.Has("targetNames"));
  EXPECT_EQ(skin_mesh.extras.Get("targetNames").ArrayLen(), values.size());
  EXPECT_EQ(skin_mesh.extras.Get("targetNames").Get(3).Get<std::string>(), "frame_00003");
  std::printf("6 keys: skinned %zu bytes, baked %zu bytes\n", skinned.size(), bytes.size());
}

TEST(GltfExport, NamesTargetsJointsAndAnimation) {
  REQUIRE_FACE();
  ExportAnimation anim = poses_of(rig, random_values(3u, 2), 25.0);
  anim.name = "joy";
  std::vector<std::uint8_t> bytes;
  tg::Model m;
  ASSERT_TRUE(export_and_parse(face, rig, &anim, ExportOptions{}, &bytes, &m));
  ASSERT_EQ(m.animations.size(), 1u);
  EXPECT_EQ(m.animations[0].name, "joy");
  // Morph targets of the skin mesh: every field touching it, in Rig::fields
  // order, as a positive target named after it and/or a negative one named
  // "<name>_neg"; extras.mpeg4.targets says each target's field and scale.
  const tg::Mesh& skin_mesh = m.meshes.at(static_cast<size_t>(rig.skin_mesh));
  ASSERT_TRUE(skin_mesh.extras.Has("targetNames"));
  const tg::Value& names = skin_mesh.extras.Get("targetNames");
  const tg::Value& meaning = skin_mesh.extras.Get("mpeg4").Get("targets");
  ASSERT_EQ(names.ArrayLen(), meaning.ArrayLen());
  ASSERT_EQ(skin_mesh.primitives[0].targets.size(), static_cast<size_t>(names.ArrayLen()));
  ASSERT_EQ(skin_mesh.weights.size(), static_cast<size_t>(names.ArrayLen()));
  std::vector<std::string> fields;
  for (const DisplacementField& f : rig.fields)
    for (const FieldPart& p : f.parts)
      if (p.mesh == rig.skin_mesh && !p.vertices.empty()) {
        fields.push_back(f.name);
        break;
      }
  size_t next_field = 0;
  int negative = 0;
  bool zygomaticus = false;
  for (int i = 0; i < static_cast<int>(names.ArrayLen()); ++i) {
    const std::string name = names.Get(i).Get<std::string>();
    const std::string field = meaning.Get(i).Get("field").Get<std::string>();
    const double scale = meaning.Get(i).Get("scale").GetNumberAsDouble();
    const bool neg = name == field + "_neg";
    EXPECT_TRUE(name == field || neg) << name << " for field " << field;
    EXPECT_TRUE(neg ? scale < 0.0 : scale > 0.0) << name << " scale " << scale;
    negative += neg;
    // Fields in order, each once or twice (positive before negative).
    if (next_field < fields.size() && fields[next_field] == field) {
      ++next_field;
    } else {
      ASSERT_GT(next_field, 0u);
      EXPECT_EQ(fields[next_field - 1], field) << "target " << i << " out of field order";
      EXPECT_TRUE(neg) << "a field's second target must be its negative one: " << name;
    }
    zygomaticus |= name == "zygomaticus_major_l";
  }
  EXPECT_EQ(next_field, fields.size()) << "fields without a target";
  EXPECT_GT(negative, 0) << "no signed field split into two targets";
  std::printf("%zu skin fields -> %d targets (%d negative)\n", fields.size(), static_cast<int>(names.ArrayLen()), negative);
  EXPECT_TRUE(zygomaticus) << "no zygomaticus_major_l target";
  // Sparse where sparse: a muscle touches a fraction of the skin.
  int sparse = 0;
  for (const auto& t : skin_mesh.primitives[0].targets)
    sparse += m.accessors.at(static_cast<size_t>(t.at("POSITION"))).sparse.isSparse ? 1 : 0;
  EXPECT_GT(sparse, names.ArrayLen() / 2) << sparse << " of " << names.ArrayLen() << " sparse";
  // Joints: one skin, joints head/jaw/eye_l/eye_r with the FP each pivots on.
  ASSERT_EQ(m.skins.size(), 1u);
  const std::vector<std::pair<std::string, std::string>> joints = {
      {"head", "7.1"}, {"jaw", "10.8"}, {"eye_l", "3.5"}, {"eye_r", "3.6"}};
  ASSERT_EQ(m.skins[0].joints.size(), joints.size());
  for (size_t j = 0; j < joints.size(); ++j) {
    const tg::Node& n = m.nodes.at(static_cast<size_t>(m.skins[0].joints[j]));
    EXPECT_EQ(n.name, joints[j].first);
    ASSERT_TRUE(n.extras.Has("mpeg4"));
    EXPECT_EQ(n.extras.Get("mpeg4").Get("feature_point").Get<std::string>(), joints[j].second);
  }
  EXPECT_EQ(m.nodes.at(static_cast<size_t>(m.skins[0].skeleton)).name, "head");
  // Mesh nodes carry the face's mesh names and roles.
  for (size_t i = 0; i < face.meshes.size(); ++i) {
    EXPECT_EQ(m.nodes.at(i).name, face.meshes[i].name);
    EXPECT_EQ(m.meshes.at(i).extras.Get("mpeg4").Get("role").Get<std::string>(), to_string(face.meshes[i].role));
  }
}

TEST(GltfExport, RigOnlyIsNeutralAndLoadsBackAsAFace) {
  REQUIRE_FACE();
  const fs::path dir = temp_dir("rigonly");
  const fs::path out = dir / "rig.glb";
  ASSERT_TRUE(player::write_gltf_export(face, rig, nullptr, ExportOptions{}, out.string()).ok());
  const std::vector<std::uint8_t> bytes = read_file(out);
  tg::Model m;
  std::string err;
  ASSERT_TRUE(parse_gltf(bytes, true, &m, &err)) << err;
  EXPECT_TRUE(m.animations.empty());
  EXPECT_EQ(m.skins.size(), 1u);
  const MeshPositions neutral = rig.neutral;
  EXPECT_LT(max_error(evaluate_gltf(m, -1, 0.0), neutral), 1e-6 * rig.fapu.es0);
  // A morph target at weight 1 reproduces its field at the target's recorded
  // scale s (mesh.extras.mpeg4.targets[i].scale: field weight = s x target
  // weight) exactly (checks each delta).
  const int field = rig.find_field("zygomaticus_major_l");
  ASSERT_GE(field, 0);
  double scale = 0.0;
  for (const tg::Mesh& sm : m.meshes) {
    if (!sm.extras.Has("targetNames")) continue;
    const tg::Value& names = sm.extras.Get("targetNames");
    for (int i = 0; i < static_cast<int>(names.ArrayLen()); ++i)
      if (names.Get(i).Get<std::string>() == "zygomaticus_major_l") {
        const tg::Value& s = sm.extras.Get("mpeg4").Get("targets").Get(i).Get("scale");
        scale = s.IsInt() ? s.Get<int>() : s.Get<double>();
      }
    if (scale != 0.0) break;
  }
  ASSERT_GT(scale, 0.0) << "zygomaticus_major_l has no scaled target";
  Pose pose = make_pose(rig);
  pose.weights[static_cast<size_t>(field)] = static_cast<float>(scale);
  MeshPositions expected = make_positions(rig);
  evaluate(rig, pose, &expected);
  // Every mesh the field reaches carries it as a target (the skin, and the
  // mouth bag's rim that follows the lips).
  tg::Model m1 = m;
  for (tg::Mesh& sm : m1.meshes) {
    if (!sm.extras.Has("targetNames")) continue;
    const tg::Value& names = sm.extras.Get("targetNames");
    for (int i = 0; i < static_cast<int>(names.ArrayLen()); ++i)
      if (names.Get(i).Get<std::string>() == "zygomaticus_major_l") sm.weights[static_cast<size_t>(i)] = 1.0;
  }
  EXPECT_LT(max_error(evaluate_gltf(m1, -1, 0.0), expected), 1e-6 * rig.fapu.es0);
  // The face reader takes it back (roles and FPs in extras).
  Face back;
  std::vector<std::string> warnings;
  ASSERT_TRUE(player::read_gltf_face(out.string(), &back, &warnings).ok());
  ASSERT_EQ(back.meshes.size(), face.meshes.size());
  for (size_t i = 0; i < face.meshes.size(); ++i) {
    EXPECT_EQ(back.meshes[i].role, face.meshes[i].role);
    EXPECT_EQ(back.meshes[i].positions.size(), face.meshes[i].positions.size());
  }
  for (int d = 0; d < kNumFeaturePoints; ++d)
    EXPECT_EQ(back.fps[static_cast<size_t>(d)].has_value(), face.fps[static_cast<size_t>(d)].has_value())
        << to_string(fp_from_dense_index(d));
  fs::remove_all(dir);
}

TEST(GltfExport, ResamplingInterpolatesFapValues) {
  REQUIRE_FACE();
  const std::vector<FapValues> frames = random_values(4242u, 9);
  const double rate = 25.0, fps = 60.0;
  ExportAnimation anim;
  player::KeySampler sampler(rig, rate, fps, &anim);
  for (const FapValues& v : frames) sampler.push(v);
  // Keys span the frames' 8/25 s: floor(8 · 60 / 25) + 1 = 20.
  ASSERT_EQ(anim.poses.size(), 20u);
  EXPECT_EQ(anim.frame_rate, fps);
  // The reference values of each key, computed here: position s = k·rate/fps.
  std::vector<FapValues> key_values;
  for (size_t k = 0; k < anim.poses.size(); ++k) {
    const double s = double(k) * rate / fps;
    const size_t i = static_cast<size_t>(std::floor(s + 1e-9));
    const double t = s - double(i);
    FapValues v = frames[i];
    if (t > 1e-9)
      for (int n = 3; n <= kNumFaps; ++n) v.set(n, frames[i].get(n) + t * (frames[i + 1].get(n) - frames[i].get(n)));
    key_values.push_back(v);
  }
  std::vector<std::uint8_t> bytes;
  tg::Model m;
  ASSERT_TRUE(export_and_parse(face, rig, &anim, ExportOptions{}, &bytes, &m));
  expect_faithful(m, rig, key_values, fps, (rf->name + " resampled 25 -> 60 fps").c_str());
  // Downsampling: 25 -> 10 fps keeps frames 0, 2.5, 5, 7.5 -> 4 keys.
  ExportAnimation down;
  player::KeySampler sampler2(rig, rate, 10.0, &down);
  for (const FapValues& v : frames) sampler2.push(v);
  EXPECT_EQ(down.poses.size(), 4u);
}

TEST(GltfExport, BadInputIsAnErrorAndWritesNothing) {
  REQUIRE_FACE();
  const fs::path dir = temp_dir("bad");
  ExportAnimation anim = poses_of(rig, random_values(1u, 2), 25.0);
  std::vector<std::uint8_t> bytes;
  // A rig from another face.
  Face other = face;
  other.meshes[0].positions.pop_back();
  EXPECT_EQ(player::export_gltf(other, rig, &anim, ExportOptions{}, &bytes).code, Errc::kInvalidArgument);
  // Poses that do not fit the rig, a bad rate, no keys.
  ExportAnimation bad = anim;
  bad.poses[1].weights.pop_back();
  EXPECT_EQ(player::export_gltf(face, rig, &bad, ExportOptions{}, &bytes).code, Errc::kInvalidArgument);
  bad = anim;
  bad.frame_rate = 0.0;
  EXPECT_EQ(player::export_gltf(face, rig, &bad, ExportOptions{}, &bytes).code, Errc::kInvalidArgument);
  bad.frame_rate = std::nan("");
  EXPECT_EQ(player::export_gltf(face, rig, &bad, ExportOptions{}, &bytes).code, Errc::kInvalidArgument);
  bad = anim;
  bad.poses.clear();
  EXPECT_EQ(player::export_gltf(face, rig, &bad, ExportOptions{}, &bytes).code, Errc::kInvalidArgument);
  // Baked without an animation; baked over the size limit.
  ExportOptions baked;
  baked.baked = true;
  EXPECT_EQ(player::export_gltf(face, rig, nullptr, baked, &bytes).code, Errc::kInvalidArgument);
  baked.max_bytes = 1000;
  const Status over = player::export_gltf(face, rig, &anim, baked, &bytes);
  EXPECT_EQ(over.code, Errc::kInvalidArgument);
  EXPECT_NE(over.message.find("--frames"), std::string::npos) << over.message;
  // A broken triangle, a NaN vertex.
  other = face;
  other.meshes[0].triangles.push_back({0, 1, static_cast<unsigned>(other.meshes[0].positions.size())});
  EXPECT_EQ(player::export_gltf(other, rig, &anim, ExportOptions{}, &bytes).code, Errc::kInvalidMesh);
  other = face;
  other.meshes[0].positions[0].x = std::nanf("");
  EXPECT_EQ(player::export_gltf(other, rig, &anim, ExportOptions{}, &bytes).code, Errc::kInvalidMesh);
  // Files: a bad extension, a missing folder, and an error after a good file existed.
  EXPECT_EQ(player::write_gltf_export(face, rig, &anim, ExportOptions{}, (dir / "x.obj").string()).code,
            Errc::kInvalidArgument);
  EXPECT_EQ(player::write_gltf_export(face, rig, &anim, ExportOptions{}, (dir / "no/such/x.glb").string()).code,
            Errc::kIoError);
  const fs::path good = dir / "good.glb";
  ASSERT_TRUE(player::write_gltf_export(face, rig, &anim, ExportOptions{}, good.string()).ok());
  const auto good_size = fs::file_size(good);
  bad = anim;
  bad.frame_rate = -1.0;
  EXPECT_FALSE(player::write_gltf_export(face, rig, &bad, ExportOptions{}, good.string()).ok());
  EXPECT_EQ(fs::file_size(good), good_size);  // the old file, untouched
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"good.glb"});  // no temporaries
  fs::remove_all(dir);
}

// --- The command line ---------------------------------------------------------------

// Exit code of a shell command (tests/support/cli_run.h).
int run(const std::string& cmd) { return test::run_command(cmd).code; }

using test::quote;

// The test face as a .glb for the CLI (the face writer's file).
fs::path face_file(const fs::path& dir) {
  const fs::path p = dir / "face.glb";
  EXPECT_TRUE(player::write_gltf_face(test_face()->face, p.string()).ok());
  return p;
}

TEST(GltfExportCli, ExportsAStreamRangeFaithfully) {
  REQUIRE_FACE();
  const fs::path dir = temp_dir("cli");
  const fs::path stream = test::source_dir() / "samples/streams/joy.fap";
  const fs::path out = dir / "joy.glb";
  ASSERT_EQ(run(std::string(FBAPLAYER_PATH) + " export " + quote(stream) + " --face " + quote(face_file(dir)) +
                " -o " + quote(out) + " --frames 10:40"),
            0);
  // The player's values of frames 10..40, from the shared playback loop.
  player::Playback playback;
  ASSERT_TRUE(playback.open(stream.string()).ok());
  std::vector<FapValues> values;
  FapValues v;
  std::int64_t frame = 0;
  while (playback.next(&v, &frame))
    if (frame >= 10 && frame <= 40) values.push_back(v);
  ASSERT_EQ(values.size(), 31u);
  // The CLI rebuilt the rig from the written face; so do we (same file, same rig).
  Face f;
  ASSERT_TRUE(player::load_face((dir / "face.glb").string(), player::FaceLoadOptions{}, &f).ok());
  Rig r;
  ASSERT_TRUE(build_rig(f, RigOptions{}, &r).ok());
  tg::Model m;
  std::string err;
  ASSERT_TRUE(parse_gltf(read_file(out), true, &m, &err)) << err;
  ASSERT_EQ(m.animations.size(), 1u);
  EXPECT_EQ(m.animations[0].name, "joy");
  expect_faithful(m, r, values, playback.frame_rate(), "CLI joy.fap frames 10:40");
  expect_unit_weights(m, "CLI joy.fap frames 10:40");
  // --fps and .gltf: 25 -> 50 fps over frames 0..4 gives 9 keys.
  const fs::path out2 = dir / "joy50.gltf";
  ASSERT_EQ(run(std::string(FBAPLAYER_PATH) + " export " + quote(stream) + " --face " + quote(dir / "face.glb") +
                " -o " + quote(out2) + " --frames 0:4 --fps 50"),
            0);
  tg::Model m2;
  ASSERT_TRUE(parse_gltf(read_file(out2), false, &m2, &err)) << err;
  EXPECT_EQ(read_accessor(m2, m2.animations.at(0).samplers.at(0).input).size(), 9u);
  // --no-animation without a stream.
  const fs::path out3 = dir / "rig.glb";
  ASSERT_EQ(run(std::string(FBAPLAYER_PATH) + " export --no-animation --face " + quote(dir / "face.glb") + " -o " +
                quote(out3)),
            0);
  tg::Model m3;
  ASSERT_TRUE(parse_gltf(read_file(out3), true, &m3, &err)) << err;
  EXPECT_TRUE(m3.animations.empty());
  // Rig only: each FAP alone over its default range drives every target
  // within [0, 1] (target weight = field weight / the target's scale).
  std::map<std::string, std::vector<std::pair<size_t, double>>> scales;  // field name -> (field index, scale)
  std::vector<std::string> field_names;
  for (const DisplacementField& fd : r.fields) field_names.push_back(fd.name);
  const tg::Value& meaning = m3.meshes.at(static_cast<size_t>(r.skin_mesh)).extras.Get("mpeg4").Get("targets");
  for (int i = 0; i < static_cast<int>(meaning.ArrayLen()); ++i) {
    const std::string fname = meaning.Get(i).Get("field").Get<std::string>();
    const auto it = std::find(field_names.begin(), field_names.end(), fname);
    ASSERT_NE(it, field_names.end()) << fname;
    scales[fname].emplace_back(static_cast<size_t>(it - field_names.begin()),
                               meaning.Get(i).Get("scale").GetNumberAsDouble());
  }
  double worst = 0.0;
  Pose pose = make_pose(r);
  for (int n = 3; n <= kNumFaps; ++n)
    for (int sign : {1, -1}) {
      if (sign < 0 && fap_info(n).unidirectional) continue;  // range [0, max]
      FapValues fv;
      fv.set(n, sign * fap_default_range(n));
      fap_to_pose(r, fv, &pose);
      for (const auto& [fname, list] : scales) {
        const double w = pose.weights.at(list.front().first);
        double best = 0.0;  // the weight of the target of w's sign
        bool covered = w == 0.0;
        for (const auto& [fi, scale] : list)
          if ((w > 0.0) == (scale > 0.0) && w != 0.0) {
            best = w / scale;
            covered = true;
          }
        EXPECT_TRUE(covered || std::abs(w) < 1e-6) << fname << ": FAP " << n << " weight " << w << " has no target";
        worst = std::max(worst, best);
      }
    }
  std::printf("rig only: largest target weight over the default FAP ranges %.9g\n", worst);
  EXPECT_LE(worst, 1.0 + 1e-6);
  EXPECT_GT(worst, 0.99);  // each target is scaled to its range, not beyond
  fs::remove_all(dir);
}

TEST(GltfExportCli, BadInputFailsWithoutOutput) {
  REQUIRE_FACE();
  const fs::path dir = temp_dir("clibad");
  const fs::path face_glb = face_file(dir);
  const std::string exe = FBAPLAYER_PATH;
  const fs::path stream = test::source_dir() / "samples/streams/joy.fap";
  // A stream that breaks half-way: the first frames are fine.
  const fs::path broken = dir / "broken.fap";
  {
    std::ifstream in(stream);
    std::ofstream o(broken);
    std::string line;
    for (int i = 0; i < 20 && std::getline(in, line); ++i) o << line << "\n";
    o << "this is not a mask line\n";
  }
  const fs::path out = dir / "out.glb";
  const std::string base = " --face " + quote(face_glb) + " -o " + quote(out);
  EXPECT_EQ(run(exe + " export " + quote(broken) + base), 1);
  EXPECT_EQ(run(exe + " export " + quote(dir / "missing.fap") + base), 1);
  EXPECT_NE(run(exe + " export " + quote(stream) + " --face " + quote(dir / "missing.glb") + " -o " + quote(out)), 0);
  EXPECT_EQ(run(exe + " export " + quote(stream) + base + " --frames 9:3"), 2);
  EXPECT_EQ(run(exe + " export " + quote(stream) + base + " --frames 5000:6000"), 1);  // input-dependent: rejected
  EXPECT_EQ(run(exe + " export " + quote(stream) + base + " --fps 0"), 2);
  EXPECT_EQ(run(exe + " export " + quote(stream) + base + " --fps abc"), 2);
  EXPECT_EQ(run(exe + " export " + quote(stream) + base + " --baked --no-animation"), 2);
  EXPECT_EQ(run(exe + " export " + quote(stream) + " --face " + quote(face_glb) + " -o " + quote(dir / "x.png")), 2);
  EXPECT_EQ(run(exe + " export " + quote(stream) + " --face " + quote(face_glb)), 2);  // no -o
  EXPECT_EQ(run(exe + " export " + quote(stream) + base + " --bogus"), 2);
  // --html: its options alone, no three.js there, a missing audio file: nothing written (not even OUT).
  EXPECT_EQ(run(exe + " export " + quote(stream) + base + " --audio " + quote(stream)), 2);
  EXPECT_EQ(run(exe + " export " + quote(stream) + base + " --html --threejs " + quote(dir / "none")), 1);
  EXPECT_EQ(run(exe + " export " + quote(stream) + base + " --html --audio " + quote(dir / "none.wav")), 1);
  EXPECT_NE(run(exe + " export " + quote(stream) + " --face " + quote(face_glb) + " -o " + quote(dir / "no/dir/x.glb")),
            0);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"broken.fap", "face.glb"}));
  fs::remove_all(dir);
}

// --- The Khronos glTF Validator ------------------------------------------------------

TEST(GltfExportValidator, KhronosValidatorFindsNoErrors) {
  REQUIRE_FACE();
  const fs::path script = test::source_dir() / "tests/gltf_validator/validate.js";
  FBA_REQUIRE_TOOL("node");
  FBA_REQUIRE_NPM("tests/gltf_validator", "gltf-validator");
  const fs::path dir = temp_dir("validator");
  const ExportAnimation anim = poses_of(rig, random_values(5u, 8), 25.0);
  ExportOptions baked;
  baked.baked = true;
  std::vector<fs::path> files = {dir / "skinned.glb", dir / "skinned.gltf", dir / "baked.glb", dir / "rig.glb"};
  ASSERT_TRUE(player::write_gltf_export(face, rig, &anim, ExportOptions{}, files[0].string()).ok());
  ASSERT_TRUE(player::write_gltf_export(face, rig, &anim, ExportOptions{}, files[1].string()).ok());
  ASSERT_TRUE(player::write_gltf_export(face, rig, &anim, baked, files[2].string()).ok());
  ASSERT_TRUE(player::write_gltf_export(face, rig, nullptr, ExportOptions{}, files[3].string()).ok());
  std::string cmd = "node " + quote(script);
  for (const fs::path& f : files) cmd += " " + quote(f);
  const test::CliRun r = test::run_command(cmd);
  // Summaries and issues (errors, warnings, infos) for the test log.
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);)
    if (line.find("errors,") != std::string::npos || line.find(": error:") != std::string::npos ||
        line.find(": warning:") != std::string::npos || line.find(": info:") != std::string::npos)
      std::printf("%s\n", line.c_str());
  EXPECT_EQ(r.code, 0) << r.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fba
