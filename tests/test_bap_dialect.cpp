// BAP dialects and extension BAPs.
//
// The .bap reader reports the mask width it read; a "3.2" header over 186
// flags (VREng's files, spec §3.3/§4.1) is recognised as the vreng dialect and
// read in VREng's unit (value/555 deg, translations value/300 m). Hand-made
// files in tests/data/bap reproduce VREng's sit.bap and pivot.bap values (spec
// §4.1 tables); the poses are measured on the full H-Anim skeleton and the
// expected joint positions computed here from the skeleton with the test's
// own rotation formula and the spec's unit (not read back from the code).
// Extension BAPs (187-296) move nothing unless the body maps them, and then
// turn their joint by the amount.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "codec/bap_text.h"
#include "fba/body/bap_semantics.h"
#include "fba/body/body_rig.h"
#include "fba/body/hanim.h"
#include "player/io/body_gltf.h"
#include "player/playback/bap_stream.h"
#include "player/playback/playback.h"
#include "tests/support/hanim_test_body.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;
// Spec §3.3: VREng reads a 3.2 value as value/555 degrees, translations value/300 (m).
constexpr double kVreng32Rad = kPi / 180.0 / 555.0;

std::string data(const char* name) { return (test::source_dir() / "tests/data/bap" / name).string(); }

// Rodrigues rotation of v about unit axis a by angle t (the test's own formula).
glm::dvec3 rotate(glm::dvec3 v, glm::dvec3 a, double t) {
  return v * std::cos(t) + glm::cross(a, v) * std::sin(t) + a * glm::dot(a, v) * (1.0 - std::cos(t));
}

glm::dvec3 neutral(const char* joint) { return glm::dvec3(hanim_joint(find_hanim_joint(joint)).centre); }

// Plays a .bap through Playback with the dialect it asks for (or recognised),
// and returns the world joint positions of the last output frame on the
// H-Anim skeleton, with the units used.
struct Played {
  std::vector<glm::dvec3> joints;  // per H-Anim joint
  player::BapStreamUnits units;
  bool ok = false;
};
Played play_last(const std::string& path, BapConvention c, std::optional<BapDialect> forced = std::nullopt) {
  Played out;
  static Body body = [] {
    Body b = test::hanim_body();
    EXPECT_TRUE(check_body(&b).ok());
    return b;
  }();
  player::Playback pb;
  const Status s = pb.open(path);
  EXPECT_TRUE(s.ok()) << s.message;
  if (!s.ok()) return out;
  out.units = player::bap_stream_units(pb.bap_text_layout(), forced);
  BodyRig rig;
  EXPECT_TRUE(rig.init(body, c, out.units.units).ok());
  FapValues fv;
  std::int64_t n = 0;
  BapValues last{};
  while (pb.next(&fv, &n)) last = pb.bap_values();
  EXPECT_TRUE(pb.status().ok()) << pb.status().message;
  BodyPose pose;
  rig.pose(last, &pose);
  for (const auto& w : pose.world) out.joints.emplace_back(w[3]);
  out.ok = true;
  return out;
}

glm::dvec3 at(const Played& p, const char* joint) { return p.joints[static_cast<std::size_t>(find_hanim_joint(joint))]; }

TEST(BapDialect, ReaderReportsTheMaskWidth) {
  struct Case {
    const char* file;
    const char* version;
    int flags;
  };
  for (const Case& c : {Case{"vreng_sit.bap", "3.2", 186}, Case{"vreng_pivot.bap", "3.2", 186},
                        Case{"mpeg4_pivot.bap", "3.2", 296}, Case{"v31_pivot.bap", "3.1", 186}}) {
    codec::BapTextReader r;
    ASSERT_TRUE(r.open(data(c.file)).ok()) << c.file << ": " << r.status().message;
    EXPECT_EQ(r.layout().version, c.version) << c.file;
    EXPECT_EQ(r.layout().mask_flags, c.flags) << c.file;
    EXPECT_EQ(r.bap_count(), c.flags) << c.file;
    BapFrame f;
    int frames = 0;
    while (r.next_frame(&f)) ++frames;
    EXPECT_TRUE(r.status().ok()) << r.status().message;
    EXPECT_EQ(frames, 3) << c.file;
    EXPECT_EQ(f.get(184), c.file == std::string("vreng_sit.bap") ? 0 : 50000) << c.file;
  }
  // Neither 296 nor 186: an error at the mask line; widths may not change within a file.
  codec::BapTextReader bad;
  const Status s = bad.open(data("bad_width.bap"));
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("bad_width.bap:3: mask line has 200 flags, expected 296 (BAP 3.2) or 186 (VREng's 3.2)"),
            std::string::npos)
      << s.message;
  codec::BapTextReader mixed;
  ASSERT_TRUE(mixed.open(data("mixed_width.bap")).ok());
  BapFrame f;
  EXPECT_TRUE(mixed.next_frame(&f));
  EXPECT_FALSE(mixed.next_frame(&f));
  EXPECT_NE(mixed.status().message.find("mixed_width.bap:5: mask line has 186 flags, expected 296 as the first mask line (line 3)"),
            std::string::npos)
      << mixed.status().message;
  // 3.1 takes 186 flags only.
  codec::BapTextReader v31;
  std::string text = "3.1 x 10 1\n";
  for (int i = 0; i < 296; ++i) text += i ? " 0" : "0";
  EXPECT_FALSE(v31.open_memory(text + "\n0\n", "w.bap").ok());
}

TEST(BapDialect, RecognisedOnlyFromA32HeaderOver186Flags) {
  struct Case {
    const char* file;
    BapDialect want;
  };
  for (const Case& c : {Case{"vreng_sit.bap", BapDialect::kVreng}, Case{"vreng_pivot.bap", BapDialect::kVreng},
                        Case{"mpeg4_pivot.bap", BapDialect::kMpeg4}, Case{"v31_pivot.bap", BapDialect::kMpeg4}}) {
    codec::BapTextReader r;
    ASSERT_TRUE(r.open(data(c.file)).ok());
    const player::BapStreamUnits u = player::bap_stream_units(&r.layout(), std::nullopt);
    EXPECT_EQ(u.dialect, c.want) << c.file;
    EXPECT_TRUE(u.recognised);
    if (c.want == BapDialect::kVreng) {
      ASSERT_EQ(u.warnings.size(), 1u) << c.file;
      EXPECT_NE(u.warnings[0].find(std::string(c.file) + ":"), std::string::npos) << u.warnings[0];
      EXPECT_NE(u.warnings[0].find("read as VREng 3.2 (value/555 deg"), std::string::npos) << u.warnings[0];
      EXPECT_NE(u.warnings[0].find("use --bap-dialect to override"), std::string::npos) << u.warnings[0];
      EXPECT_NEAR(u.units.radians_per_unit, kVreng32Rad, 1e-15);
      EXPECT_NEAR(u.units.metres_per_unit, 1.0 / 300.0, 1e-15);
    } else {
      EXPECT_TRUE(u.warnings.empty()) << c.file;
      EXPECT_EQ(u.units.radians_per_unit, 1e-5);
      EXPECT_EQ(u.units.metres_per_unit, 1e-3);
    }
    // Forced: as given, no recognition warning.
    const player::BapStreamUnits m = player::bap_stream_units(&r.layout(), BapDialect::kMpeg4);
    EXPECT_EQ(m.dialect, BapDialect::kMpeg4);
    EXPECT_FALSE(m.recognised);
    EXPECT_TRUE(m.warnings.empty());
  }
  // Binary streams are MPEG-4.
  EXPECT_EQ(player::bap_stream_units(nullptr, std::nullopt).dialect, BapDialect::kMpeg4);
}

// Every real .bap the project has (the reference decodes of the EMMA streams,
// 296 flags under 3.2: spec §4.2) stays MPEG-4, with no warning.
TEST(BapDialect, ReferenceDecodesAreMpeg4) {
  FBA_REQUIRE_SHARED();
  int files = 0;
  for (const auto& e : fs::directory_iterator(test::shared_dir() / "conformance/fba/expected")) {
    if (e.path().extension() != ".bap") continue;
    codec::BapTextReader r;
    ASSERT_TRUE(r.open(e.path().string()).ok()) << e.path() << ": " << r.status().message;
    EXPECT_EQ(r.layout().mask_flags, 296) << e.path();
    const player::BapStreamUnits u = player::bap_stream_units(&r.layout(), std::nullopt);
    EXPECT_EQ(u.dialect, BapDialect::kMpeg4) << e.path();
    EXPECT_TRUE(u.warnings.empty()) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 5);
}

// sit.bap in VREng's unit with Greta's leg senses (spec §5): thighs horizontal
// forward, shanks as in the neutral posture, the root lowered 90/300 m and
// shifted 90/300 m along +X (182 lateral). In MPEG-4 units only 28.6 degrees.
TEST(BapDialect, VrengSitThighsHorizontalForward) {
  const Played p = play_last(data("vreng_sit.bap"), BapConvention::kGreta);
  ASSERT_TRUE(p.ok);
  ASSERT_EQ(p.units.dialect, BapDialect::kVreng);
  const glm::dvec3 t(90.0 / 300.0, -90.0 / 300.0, 0.0);
  const double hip_angle = -50000 * kVreng32Rad, knee_angle = 50000 * kVreng32Rad;
  EXPECT_NEAR(hip_angle * 180.0 / kPi, -90.09, 0.01);
  EXPECT_LT(glm::length(at(p, "HumanoidRoot") - (neutral("HumanoidRoot") + t)), 1e-5);
  for (const char* side : {"l_", "r_"}) {
    const std::string s = side;
    const glm::dvec3 hip0 = neutral((s + "hip").c_str()), knee0 = neutral((s + "knee").c_str()),
                     ankle0 = neutral((s + "ankle").c_str());
    const glm::dvec3 hip = at(p, (s + "hip").c_str()), knee = at(p, (s + "knee").c_str()), ankle = at(p, (s + "ankle").c_str());
    // Computed from the skeleton: hip moves with the root; thigh turned about +X by the hip angle,
    // shank by hip then knee angle.
    const glm::dvec3 want_knee = hip0 + t + rotate(knee0 - hip0, {1, 0, 0}, hip_angle);
    const glm::dvec3 want_ankle = want_knee + rotate(rotate(ankle0 - knee0, {1, 0, 0}, knee_angle), {1, 0, 0}, hip_angle);
    EXPECT_LT(glm::length(hip - (hip0 + t)), 1e-5) << s;
    EXPECT_LT(glm::length(knee - want_knee), 1e-4) << s;
    EXPECT_LT(glm::length(ankle - want_ankle), 1e-4) << s;
    // The spec's outcome: the thigh turned 90 degrees forward, horizontal (within the 4.2 degrees
    // the neutral thigh of Table 2 leans forward) and forward; the shank as in the neutral posture.
    const glm::dvec3 thigh = glm::normalize(knee - hip), thigh0 = glm::normalize(knee0 - hip0);
    const double turned = std::atan2(thigh0.y * thigh.z - thigh0.z * thigh.y, thigh0.y * thigh.y + thigh0.z * thigh.z);  // about +X
    EXPECT_NEAR(turned * 180.0 / kPi, -50000.0 / 555.0, 0.01) << s;
    EXPECT_LT(std::abs(thigh.y), std::sin(5.0 * kPi / 180.0)) << s << " thigh " << thigh.y;
    EXPECT_GT(thigh.z, 0.99) << s;
    EXPECT_LT(glm::length((ankle - knee) - (ankle0 - knee0)), 2e-3) << s;
    // Spec §5 knees at y 0.854 with a 0.09 m drop and z +0.43: here y 0.854 + 0.09 - 0.30.
    EXPECT_NEAR(knee.y, 0.854 + 0.090 - 0.300, 0.005) << s;
    EXPECT_NEAR(knee.z, 0.43, 0.005) << s;
  }
  // The same file read as MPEG-4: 0.5 rad (28.6 degrees) at the hip, 90 mm drop.
  const Played m = play_last(data("vreng_sit.bap"), BapConvention::kGreta, BapDialect::kMpeg4);
  ASSERT_TRUE(m.ok);
  const glm::dvec3 thigh0 = glm::normalize(neutral("l_knee") - neutral("l_hip"));
  const glm::dvec3 thigh = glm::normalize(at(m, "l_knee") - at(m, "l_hip"));
  EXPECT_NEAR(std::acos(glm::dot(thigh0, thigh)) * 180.0 / kPi, 28.648, 0.01);
  EXPECT_NEAR(at(m, "HumanoidRoot").y - neutral("HumanoidRoot").y, -0.090, 1e-5);
}

// pivot.bap: 184 body turn to 50000 = 90 degrees in VREng's unit, toward the
// body's own left (counter-clockwise from above): the right shoulder ends up in
// front of the left one; shoulder height unchanged (spec §5: l_shoulder
// (-0.067, 1.438, -0.175), r_shoulder (-0.066, 1.438, +0.231)). The same
// values in a 296-flag 3.2 file or a 3.1 file are MPEG-4: 28.6 degrees.
TEST(BapDialect, VrengPivotQuarterTurn) {
  for (const BapConvention c : {BapConvention::kVisage, BapConvention::kGreta}) {
    const Played p = play_last(data("vreng_pivot.bap"), c);
    ASSERT_TRUE(p.ok);
    const glm::dvec3 root0 = neutral("HumanoidRoot");
    for (const char* j : {"l_shoulder", "r_shoulder", "skullbase"}) {
      const glm::dvec3 want = root0 + rotate(neutral(j) - root0, {0, 1, 0}, 50000 * kVreng32Rad);
      EXPECT_LT(glm::length(at(p, j) - want), 1e-4) << j;
      EXPECT_NEAR(at(p, j).y, neutral(j).y, 1e-5) << j;
    }
    EXPECT_NEAR(at(p, "l_shoulder").x, -0.067, 0.005);
    EXPECT_NEAR(at(p, "l_shoulder").z, -0.175, 0.005);
    EXPECT_NEAR(at(p, "r_shoulder").z, 0.231, 0.005);
    for (const char* file : {"mpeg4_pivot.bap", "v31_pivot.bap"}) {
      const Played m = play_last(data(file), c);
      ASSERT_TRUE(m.ok);
      const glm::dvec3 a = neutral("r_shoulder") - neutral("l_shoulder"), b = at(m, "r_shoulder") - at(m, "l_shoulder");
      const double turn = std::atan2(glm::cross(a, b).y, glm::dot(a, b));
      EXPECT_NEAR(turn * 180.0 / kPi, 28.648, 0.01) << file;
    }
  }
}

// VREng values rewritten in MPEG-4 units (convert, encode): same angle, same translation.
TEST(BapDialect, ToMpeg4Units) {
  BapFrame f;
  f.set(4, -50000);
  f.set(181, -90);
  f.set(190, 1000);
  BapFrame g;
  ASSERT_TRUE(to_mpeg4_units(f, bap_units(BapDialect::kVreng, "3.2"), &g).ok());
  EXPECT_EQ(g.get(4), static_cast<std::int32_t>(std::lround(-50000 * kVreng32Rad * 1e5)));
  EXPECT_EQ(g.get(181), -300);  // -90/300 m = -300 mm
  EXPECT_EQ(g.get(190), static_cast<std::int32_t>(std::lround(1000 * kVreng32Rad * 1e5)));
  EXPECT_FALSE(g.has(5));
  BapFrame big;
  big.set(32, 2000000000);
  EXPECT_EQ(to_mpeg4_units(big, bap_units(BapDialect::kVreng, "3.2"), &g).code, Errc::kOutOfRange);
}

// Extension BAPs: without a mapping the body does not move and the rig says
// which are ignored; with one, the joint turns about the axis by the amount.
TEST(ExtensionBaps, IgnoredWithoutAMappingAppliedWithOne) {
  Body plain = test::hanim_body();
  ASSERT_TRUE(check_body(&plain).ok());
  BapValues v{};
  v[189] = 157080;  // BAP 190: +pi/2 in 1e-5 rad
  v[249] = -2000;   // BAP 250
  BodyPose pose, neutral_pose;
  {
    BodyRig rig;
    ASSERT_TRUE(rig.init(plain, BapConvention::kVisage, BapUnits{}).ok());
    rig.pose(v, &pose);
    rig.pose(BapValues{}, &neutral_pose);
    for (std::size_t j = 0; j < pose.world.size(); ++j)
      EXPECT_EQ(glm::dvec3(pose.world[j][3]), glm::dvec3(neutral_pose.world[j][3])) << plain.joints[j].name;
    EXPECT_EQ(rig.unmapped_extension_baps(v), (std::vector<int>{190, 250}));
    EXPECT_TRUE(rig.unmapped_extension_baps(BapValues{}).empty());
  }
  Body mapped = plain;
  const int elbow = mapped.find_joint("l_elbow");
  mapped.extension_baps.push_back({190, elbow, glm::vec3(1, 0, 0)});
  ASSERT_TRUE(check_body(&mapped).ok());
  for (const BapDialect d : {BapDialect::kMpeg4, BapDialect::kVreng}) {
    BodyRig rig;
    const BapUnits units = bap_units(d, "3.2");
    ASSERT_TRUE(rig.init(mapped, BapConvention::kVisage, units).ok());
    rig.pose(v, &pose);
    const glm::dvec3 c = neutral("l_elbow"), w0 = neutral("l_wrist");
    const double angle = 157080 * (d == BapDialect::kMpeg4 ? 1e-5 : kVreng32Rad);
    const glm::dvec3 want = c + rotate(w0 - c, {1, 0, 0}, angle);
    EXPECT_LT(glm::length(glm::dvec3(pose.world[static_cast<std::size_t>(mapped.find_joint("l_wrist"))][3]) - want), 1e-5)
        << to_string(d);
    EXPECT_EQ(rig.unmapped_extension_baps(v), std::vector<int>{250});
  }
  // Composition after the joint's standard BAPs: R = R(38 elbow flexion) * R(190).
  {
    BodyRig rig;
    ASSERT_TRUE(rig.init(mapped, BapConvention::kVisage, BapUnits{}).ok());
    BapValues both = v;
    both[37] = 50000;  // 38 l_elbow_flexion, visage axis -X
    mapped.extension_baps[0].axis = glm::vec3(0, 0, 1);
    ASSERT_TRUE(rig.init(mapped, BapConvention::kVisage, BapUnits{}).ok());
    rig.pose(both, &pose);
    const glm::dvec3 c = neutral("l_elbow"), w0 = neutral("l_wrist");
    const glm::dvec3 want = c + rotate(rotate(w0 - c, {0, 0, 1}, 1.5708), {-1, 0, 0}, 0.5);
    EXPECT_LT(glm::length(glm::dvec3(pose.world[static_cast<std::size_t>(mapped.find_joint("l_wrist"))][3]) - want), 1e-5);
  }
  // check_body rejects what a mapping may not be.
  for (const BodyExtensionBap& bad : {BodyExtensionBap{186, elbow, {1, 0, 0}}, BodyExtensionBap{297, elbow, {1, 0, 0}},
                                      BodyExtensionBap{200, 999, {1, 0, 0}}, BodyExtensionBap{200, elbow, {2, 0, 0}}}) {
    Body b = plain;
    b.extension_baps.push_back(bad);
    EXPECT_FALSE(check_body(&b).ok()) << bad.bap;
  }
  Body twice = mapped;
  twice.extension_baps.push_back(twice.extension_baps[0]);
  EXPECT_FALSE(check_body(&twice).ok());
}

// The mapping survives a body .glb (scenes[0].extras.mpeg4.body.extension_baps).
TEST(ExtensionBaps, GltfRoundTrip) {
  Body b = test::hanim_body();
  ASSERT_TRUE(check_body(&b).ok());
  b.extension_baps.push_back({190, b.find_joint("l_elbow"), glm::vec3(1, 0, 0)});
  b.extension_baps.push_back({296, b.find_joint("skullbase"), glm::vec3(0, 0.6f, 0.8f)});
  const fs::path path = fs::temp_directory_path() / ("fba_test_ext_" + std::to_string(::getpid()) + ".glb");
  ASSERT_TRUE(player::write_gltf_body(b, path.string()).ok());
  Body back;
  std::vector<std::string> w;
  const Status s = player::read_gltf_body(path.string(), &back, &w);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(back.extension_baps.size(), 2u);
  EXPECT_EQ(back.extension_baps[0].bap, 190);
  EXPECT_EQ(back.joints[static_cast<std::size_t>(back.extension_baps[0].joint)].name, "l_elbow");
  EXPECT_EQ(back.extension_baps[1].bap, 296);
  EXPECT_EQ(back.joints[static_cast<std::size_t>(back.extension_baps[1].joint)].name, "skullbase");
  EXPECT_LT(glm::length(back.extension_baps[1].axis - glm::vec3(0, 0.6f, 0.8f)), 1e-6f);
  fs::remove(path);
}

}  // namespace
}  // namespace fba
