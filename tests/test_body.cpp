// The body: BAP semantics measured on posed skeletons and skinned vertices.
//
// The expected axes come from the spec's master table, parsed here from
// shared/spec/mpeg4-bap.md (not from fba/body/bap_semantics.cpp); rotations
// are measured from the posed joints and skinned vertices (not read back from
// the table), on a full 89-joint H-Anim skeleton with two marker vertices per
// joint, and on the sample MakeHuman body.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "codec/bap_text.h"
#include "fba/body/bap_semantics.h"
#include "fba/body/body_rig.h"
#include "fba/body/hanim.h"
#include "player/playback/playback.h"
#include "tests/support/hanim_test_body.h"
#include "tests/support/sample_body.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

constexpr std::int32_t kQuarter = 157080;  // pi/2 in 1e-5 rad
constexpr double kPi = 3.14159265358979323846;

struct SpecRow {
  std::string joint;
  std::string visage, greta;  // "+X", "-Y", "tr Z"
};

// BAP 1..186 from the spec's master table (independent of the code's table).
std::map<int, SpecRow> spec_rows() {
  std::ifstream in(test::shared_dir() / "spec" / "mpeg4-bap.md");
  std::map<int, SpecRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '|')) {
      const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    }
    if (cells.size() < 12 || cells[1].empty() || cells[1].find_first_not_of("0123456789") != std::string::npos) continue;
    const int n = std::stoi(cells[1]);
    if (n < 1 || n > 186) continue;
    auto ascii = [](std::string s) {
      const std::string minus = "\xe2\x88\x92";
      for (auto p = s.find(minus); p != std::string::npos; p = s.find(minus)) s.replace(p, minus.size(), "-");
      return s;
    };
    rows[n] = {cells[3] == "vt_10" ? "vt10" : cells[3], ascii(cells[6]), ascii(cells[8])};
  }
  return rows;
}

glm::dvec3 axis_from(const std::string& s) {
  const char c = s.back();
  const double sign = s[0] == '-' ? -1.0 : 1.0;
  return glm::dvec3(c == 'X' ? sign : 0.0, c == 'Y' ? sign : 0.0, c == 'Z' ? sign : 0.0);
}

// Rodrigues rotation of v about unit axis a by angle t (test's own formula).
glm::dvec3 rotate(glm::dvec3 v, glm::dvec3 a, double t) {
  return v * std::cos(t) + glm::cross(a, v) * std::sin(t) + a * glm::dot(a, v) * (1.0 - std::cos(t));
}

using test::hanim_body;
using test::kMarkA;
using test::kMarkB;

BapValues one(int n, std::int32_t v) {
  BapValues values{};
  values[static_cast<std::size_t>(n - 1)] = v;
  return values;
}

class BodyConventions : public ::testing::TestWithParam<BapConvention> {};

// Each rotation BAP alone at +-a quarter turn turns both marker vertices of its
// joint about the joint centre, about the spec's axis, by exactly 90 degrees.
TEST_P(BodyConventions, QuarterTurnRotatesMarkersAboutTheSpecAxis) {
  FBA_REQUIRE_SHARED();
  const BapConvention c = GetParam();
  const auto rows = spec_rows();
  ASSERT_EQ(rows.size(), 186u) << "could not parse the spec's master table";
  Body body = hanim_body();
  ASSERT_TRUE(check_body(&body).ok());
  BodyRig rig;
  ASSERT_TRUE(rig.init(body, c, bap_units(BapDialect::kMpeg4, "3.2")).ok());
  BodyPose pose;
  BodyPositions pos;
  int checked = 0;
  for (int n = 1; n <= 186; ++n) {
    const SpecRow& row = rows.at(n);
    const std::string& axis_text = c == BapConvention::kGreta ? row.greta : row.visage;
    if (axis_text.rfind("tr", 0) == 0) continue;  // translations: below
    if (c == BapConvention::kVreng && bap_dof(n, c).kind == BapDofKind::kNone) continue;
    const int h = find_hanim_joint(row.joint);
    ASSERT_GE(h, 0) << row.joint;
    // vreng's own table differs; its axis is checked for being a body axis only.
    const glm::dvec3 expected_axis = c == BapConvention::kVreng ? glm::dvec3(bap_dof(n, c).axis) : axis_from(axis_text);
    for (const int sign : {1, -1}) {
      rig.pose(one(n, sign * kQuarter), &pose);
      rig.skin(pose, &pos);
      const glm::dvec3 centre = hanim_joint(h).centre;
      for (int k = 0; k < 2; ++k) {
        const glm::dvec3 neutral = glm::dvec3(body.meshes.meshes[0].positions[static_cast<std::size_t>(2 * h + k)]);
        const glm::dvec3 want = centre + rotate(neutral - centre, expected_axis, sign * kQuarter * 1e-5);
        const glm::dvec3 got = pos[0][static_cast<std::size_t>(2 * h + k)];
        EXPECT_LT(glm::length(got - want), 2e-6) << "BAP " << n << " (" << bap_name(n) << ") at " << sign * kQuarter
                                                 << ": marker " << k << " of " << row.joint;
      }
      // Every other joint's markers stay unless they are descendants of it.
      for (int o = 0; o < kNumHanimJoints; ++o) {
        if (hanim_is_ancestor(h, o)) continue;
        const glm::dvec3 got = pos[0][static_cast<std::size_t>(2 * o)];
        EXPECT_LT(glm::length(got - glm::dvec3(body.meshes.meshes[0].positions[static_cast<std::size_t>(2 * o)])), 1e-6)
            << "BAP " << n << " moved " << hanim_joint(o).name;
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, c == BapConvention::kVreng ? 50 : 183);  // 186 minus the 3 translations
}

// A left BAP and its right twin with the mirrored value (same value for
// X-axis DOFs, opposite for Y and Z, spec §1.2 notes) give mirror-image poses.
TEST_P(BodyConventions, MirrorTwinsGiveMirrorPoses) {
  const BapConvention c = GetParam();
  Body body = hanim_body();
  // Make the skeleton exactly symmetric (Table 2 is, to 1e-4; force it).
  for (auto& j : body.joints) {
    const int m = hanim_mirror(j.hanim < 0 ? find_hanim_joint(j.name) : j.hanim);
    if (j.name[0] == 'r' && j.name[1] == '_') {
      j.centre = hanim_joint(m).centre * glm::vec3(-1, 1, 1);
    } else if (m == find_hanim_joint(j.name)) {
      j.centre.x = 0.0f;
    }
  }
  for (int h = 0; h < kNumHanimJoints; ++h)
    for (int k = 0; k < 2; ++k) {
      const glm::vec3 off = k == 0 ? kMarkA : kMarkB;
      const std::string& name = body.joints[static_cast<std::size_t>(h)].name;
      const bool right = name.rfind("r_", 0) == 0, left = name.rfind("l_", 0) == 0;
      body.meshes.meshes[0].positions[static_cast<std::size_t>(2 * h + k)] =
          body.joints[static_cast<std::size_t>(h)].centre +
          off * glm::vec3(right ? -1.0f : left ? 1.0f : 0.0f, 1.0f, 1.0f);
    }
  ASSERT_TRUE(check_body(&body).ok());
  BodyRig rig;
  ASSERT_TRUE(rig.init(body, c, bap_units(BapDialect::kMpeg4, "3.2")).ok());
  BodyPose pose;
  BodyPositions left, right;
  int pairs = 0;
  for (int n = 1; n <= 186; ++n) {
    const BapDof d = bap_dof(n, c);
    if (d.kind != BapDofKind::kRotation) continue;
    const std::string name = bap_name(n);
    if (name.rfind("l_", 0) != 0) continue;
    const int twin = n + 1;  // the spec numbers every right BAP right after its left twin
    ASSERT_EQ(bap_name(twin), "r_" + name.substr(2));
    const BapDof dt = bap_dof(twin, c);
    if (dt.kind != BapDofKind::kRotation) continue;
    const bool x_axis = d.axis.x != 0.0f;
    rig.pose(one(n, 60000), &pose);
    rig.skin(pose, &left);
    rig.pose(one(twin, x_axis ? 60000 : -60000), &pose);
    rig.skin(pose, &right);
    const bool mirrored_convention = c != BapConvention::kVreng;
    double worst = 0.0;
    for (int h = 0; h < kNumHanimJoints; ++h) {
      const int m = hanim_mirror(h);
      for (int k = 0; k < 2; ++k) {
        const glm::vec3 a = left[0][static_cast<std::size_t>(2 * h + k)], b = right[0][static_cast<std::size_t>(2 * m + k)];
        worst = std::max(worst, static_cast<double>(glm::length(a - b * glm::vec3(-1, 1, 1))));
      }
    }
    if (mirrored_convention) {
      EXPECT_LT(worst, 1e-5) << "BAP " << n << " " << name << " vs " << twin;
    }
    ++pairs;
  }
  EXPECT_EQ(pairs, c == BapConvention::kVreng ? 20 : 51);  // every left rotation BAP with its twin
}

INSTANTIATE_TEST_SUITE_P(All, BodyConventions,
                         ::testing::Values(BapConvention::kVisage, BapConvention::kGreta, BapConvention::kVreng),
                         [](const auto& param_info) { return std::string(to_string(param_info.param)); });

// Order within a joint: visage R = R(32) R(34) R(36) (the highest number acts
// first); Greta Rz Ry Rx. Checked on the l_elbow marker with all three DOFs.
TEST(Body, CompositionOrderWithinAJoint) {
  Body body = hanim_body();
  ASSERT_TRUE(check_body(&body).ok());
  const int sh = find_hanim_joint("l_shoulder"), el = find_hanim_joint("l_elbow");
  BapValues v{};
  v[31] = 50000;   // 32 flexion
  v[33] = 40000;   // 34 abduct
  v[35] = -30000;  // 36 twisting
  const glm::dvec3 c = hanim_joint(sh).centre;
  const glm::dvec3 p = glm::dvec3(body.meshes.meshes[0].positions[static_cast<std::size_t>(2 * el)]) - c;
  BodyPose pose;
  BodyPositions pos;
  {
    BodyRig rig;
    ASSERT_TRUE(rig.init(body, BapConvention::kVisage, {}).ok());
    rig.pose(v, &pose);
    rig.skin(pose, &pos);
    // visage axes: 32 -X, 34 +Z, 36 -Y; apply 36 first, then 34, then 32.
    const glm::dvec3 want = c + rotate(rotate(rotate(p, {0, -1, 0}, -0.3), {0, 0, 1}, 0.4), {-1, 0, 0}, 0.5);
    EXPECT_LT(glm::length(glm::dvec3(pos[0][static_cast<std::size_t>(2 * el)]) - want), 2e-6);
  }
  {
    BodyRig rig;
    ASSERT_TRUE(rig.init(body, BapConvention::kGreta, {}).ok());
    rig.pose(v, &pose);
    rig.skin(pose, &pos);
    // Greta axes: 32 +X, 34 +Z, 36 +Y; Rz Ry Rx: X first, then Y, then Z.
    const glm::dvec3 want = c + rotate(rotate(rotate(p, {1, 0, 0}, 0.5), {0, 1, 0}, -0.3), {0, 0, 1}, 0.4);
    EXPECT_LT(glm::length(glm::dvec3(pos[0][static_cast<std::size_t>(2 * el)]) - want), 2e-6);
  }
}

TEST(Body, RootTranslationInMillimetres) {
  Body body = hanim_body();
  ASSERT_TRUE(check_body(&body).ok());
  BodyRig rig;
  ASSERT_TRUE(rig.init(body, BapConvention::kVisage, bap_units(BapDialect::kMpeg4, "3.2")).ok());
  BapValues v{};
  v[180] = 30;   // 181 vertical: +30 mm
  v[181] = -20;  // 182 lateral (X)
  v[182] = 10;   // 183 frontal (Z)
  BodyPose pose;
  BodyPositions pos;
  rig.pose(v, &pose);
  rig.skin(pose, &pos);
  for (std::size_t i = 0; i < pos[0].size(); ++i) {
    const glm::vec3 d = pos[0][i] - body.meshes.meshes[0].positions[i];
    EXPECT_NEAR(d.x, -0.020f, 1e-6f);
    EXPECT_NEAR(d.y, 0.030f, 1e-6f);
    EXPECT_NEAR(d.z, 0.010f, 1e-6f);
  }
}

// ---- The sample body.

glm::dvec3 centre(const Body& b, const char* name) {
  const int j = b.find_joint(name);
  EXPECT_GE(j, 0) << name;
  return j >= 0 ? glm::dvec3(b.joints[static_cast<std::size_t>(j)].centre) : glm::dvec3(0.0);
}

// H-Anim neutral posture (spec §0): arms straight down beside the body, hands
// near the thighs, palms facing them (finger joints in a front-to-back row at
// nearly constant x, thumb in front).
TEST(SampleBody, NeutralPostureFromJoints) {
  Body b;
  const Status ls = test::load_sample_body(&b);
  ASSERT_TRUE(ls.ok()) << ls.message;
  ASSERT_FALSE(b.joints.empty());
  for (const char* s : {"l_", "r_"}) {
    const std::string p = s;
    const double side = p == "l_" ? 1.0 : -1.0;
    const glm::dvec3 sh = centre(b, (p + "shoulder").c_str()), el = centre(b, (p + "elbow").c_str()),
                     wr = centre(b, (p + "wrist").c_str()), hip = centre(b, (p + "hip").c_str()),
                     knee = centre(b, (p + "knee").c_str()), mid = centre(b, (p + "middle3").c_str());
    // Arm hangs: shoulder -> wrist within 12 degrees of straight down (the import abducts 8).
    const glm::dvec3 arm = glm::normalize(wr - sh);
    EXPECT_GT(-arm.y, std::cos(12.0 * kPi / 180.0)) << p << " arm direction " << arm.x << " " << arm.y << " " << arm.z;
    EXPECT_GT(-glm::normalize(el - sh).y, std::cos(12.0 * kPi / 180.0)) << p << "upper arm";
    EXPECT_LT(wr.y, sh.y - 0.3) << p;
    // Hands beside the thighs: wrist between knee and hip height, outside the hip, within 15 cm of it.
    EXPECT_LT(wr.y, hip.y + 0.1) << p;
    EXPECT_GT(mid.y, knee.y) << p;
    EXPECT_GT(side * wr.x, side * hip.x) << p;
    EXPECT_LT(side * wr.x - side * hip.x, 0.15) << p;
    // Palm to the thigh: knuckles index1 -> pinky1 run back (-Z), at nearly the same x;
    // thumb tip in front of the index knuckle.
    const glm::dvec3 ix = centre(b, (p + "index1").c_str()), pk = centre(b, (p + "pinky1").c_str()),
                     th = centre(b, (p + "thumb3").c_str());
    const glm::dvec3 row = glm::normalize(ix - pk);
    EXPECT_GT(row.z, 0.85) << p << " knuckle row " << row.x << " " << row.y << " " << row.z;
    EXPECT_GT(th.z, ix.z) << p;
    // The palm side (towards the thumb's curl, d x k for the left hand) faces the body's midline.
    const glm::dvec3 d = glm::normalize(centre(b, (p + "middle1").c_str()) - wr);
    const glm::dvec3 palm = side > 0 ? glm::cross(d, row) : glm::cross(row, d);
    EXPECT_LT(side * palm.x, -0.8) << p << " palm normal " << palm.x;
  }
  // Upright and symmetric: skullbase above HumanoidRoot, both on the midline.
  const glm::dvec3 root = centre(b, "HumanoidRoot"), skull = centre(b, "skullbase");
  EXPECT_GT(skull.y - root.y, 0.5);
  EXPECT_LT(std::abs(skull.x), 1e-3);
}

// On the sample body: a quarter turn of a present joint moves its child joint
// about the spec axis; a BAP of a joint the body lacks acts at its nearest
// present ancestor (vt3 tilt at vt6, subtalar at the ankle).
TEST(SampleBody, QuarterTurnsAndLevelsOfArticulation) {
  FBA_REQUIRE_SHARED();
  const auto rows = spec_rows();
  Body b;
  const Status ls = test::load_sample_body(&b);
  ASSERT_TRUE(ls.ok()) << ls.message;
  ASSERT_FALSE(b.joints.empty());
  BodyRig rig;
  ASSERT_TRUE(rig.init(b, BapConvention::kVisage, {}).ok());
  BodyPose pose;
  struct Case {
    int bap;
    const char* at;     // joint that should turn
    const char* child;  // joint whose centre is measured
  };
  for (const Case& k : {Case{32, "l_shoulder", "l_elbow"}, Case{33, "r_shoulder", "r_elbow"}, Case{38, "l_elbow", "l_wrist"},
                        Case{46, "l_wrist", "l_middle1"}, Case{4, "l_hip", "l_knee"}, Case{50, "skullbase", "l_eyeball_joint"},
                        Case{80, "vt6", "vc7"}, Case{18, "l_ankle", "l_metatarsal"}, Case{162, "r_index1", "r_index2"},
                        Case{184, "HumanoidRoot", "skullbase"}}) {
    for (const int sign : {1, -1}) {
      rig.pose(one(k.bap, sign * kQuarter), &pose);
      const int child = b.find_joint(k.child);
      ASSERT_GE(child, 0);
      const glm::dvec3 got(pose.world[static_cast<std::size_t>(child)][3]);
      const glm::dvec3 c = centre(b, k.at), q = centre(b, k.child);
      const glm::dvec3 want = c + rotate(q - c, axis_from(rows.at(k.bap).visage), sign * kPi / 2);
      EXPECT_LT(glm::length(got - want), 1e-5) << "BAP " << k.bap << " at " << k.at;
    }
  }
  EXPECT_EQ(b.joints[static_cast<std::size_t>(rig.target_joint(find_hanim_joint("vt3")))].name, "vt6");
  EXPECT_EQ(b.joints[static_cast<std::size_t>(rig.target_joint(find_hanim_joint("l_subtalar")))].name, "l_ankle");
}

// All-zero BAPs show the bind pose exactly; the skin weights are normalised.
TEST(SampleBody, ZeroFrameIsTheBindPoseAndWeightsSumToOne) {
  Body b;
  const Status ls = test::load_sample_body(&b);
  ASSERT_TRUE(ls.ok()) << ls.message;
  ASSERT_FALSE(b.meshes.meshes.empty());
  EXPECT_TRUE(check_body(&b).ok());
  std::size_t vertices = 0;
  for (const auto& sw : b.skin)
    for (const auto& w : sw.weights) {
      EXPECT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-5f);
      ++vertices;
    }
  EXPECT_GT(vertices, 13000u);
  BodyRig rig;
  ASSERT_TRUE(rig.init(b, BapConvention::kVisage, {}).ok());
  BodyPose pose;
  BodyPositions pos;
  rig.pose(BapValues{}, &pose);
  rig.skin(pose, &pos);
  for (std::size_t m = 0; m < pos.size(); ++m)
    for (std::size_t v = 0; v < pos[m].size(); ++v)
      ASSERT_LT(glm::length(pos[m][v] - b.meshes.meshes[m].positions[v]), 1e-6f);
}

// A BAP a frame does not carry keeps its last value through Playback.
TEST(Body, PlaybackHoldsUnmaskedBaps) {
  const std::string path = (std::filesystem::temp_directory_path() / ("fba_test_body_" + std::to_string(::getpid()) + ".bap")).string();
  {
    codec::BapTextWriter w;
    ASSERT_TRUE(w.open(path, "hold", 10.0).ok());
    BapFrame f;
    f.frame_number = 0;
    f.set(32, 1000);
    f.set(33, 2000);
    ASSERT_TRUE(w.write(f).ok());
    BapFrame g;
    g.frame_number = 1;
    g.set(33, -5);
    ASSERT_TRUE(w.write(g).ok());
    ASSERT_TRUE(w.finish().ok());
  }
  player::Playback pb;
  ASSERT_TRUE(pb.open(path).ok());
  EXPECT_TRUE(pb.has_bap());
  FapValues fv;
  std::int64_t n = 0;
  ASSERT_TRUE(pb.next(&fv, &n));
  EXPECT_EQ(pb.bap_values()[31], 1000);
  EXPECT_EQ(pb.bap_values()[32], 2000);
  ASSERT_TRUE(pb.next(&fv, &n));
  EXPECT_EQ(pb.bap_values()[31], 1000);  // held
  EXPECT_EQ(pb.bap_values()[32], -5);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace fba
