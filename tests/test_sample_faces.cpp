// The shipped sample faces (samples/faces/*.glb): they load, declare every FP
// the FAPU, the muscles and the jaw need, and have human FAPU proportions.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <sys/wait.h>

#include <gtest/gtest.h>

#include "fba/face/face_check.h"
#include "fba/face/fp_placement.h"
#include "player/io/face_io.h"
#include "tests/support/shared_data.h"
#include "tests/support/cli_run.h"
#include "tests/support/eval_faces.h"

namespace fba {
namespace {

struct Loaded {
  Face face;
  FaceReport report;
};

// `name`: "song", "mediapipe", "cgal-head" (tests/support/eval_faces.h).
Loaded load_sample(const char* name) {
  Loaded l;
  const Status st = eval::load_sample_face(test::source_dir(), name, &l.face);
  EXPECT_TRUE(st.ok()) << st.message;
  const Status cs = check_face(l.face, {}, &l.report);
  EXPECT_TRUE(cs.ok()) << cs.message;
  return l;
}

class SampleFace : public ::testing::TestWithParam<const char*> {};

TEST_P(SampleFace, LoadsWithRequiredFpsAndHumanProportions) {
  const Loaded l = load_sample(GetParam());
  for (FpId id : required_sample_fps()) EXPECT_TRUE(l.face.has_fp(id)) << GetParam() << ": " << to_string(id);
  ASSERT_TRUE(l.report.has_fapu);
  const Fapu& f = l.report.fapu;
  std::printf("%s: ES0 %.4g IRISD0 %.4g ENS0 %.4g MNS0 %.4g MW0 %.4g  ES0/MW0 %.3f ENS0/MNS0 %.3f\n", GetParam(), f.es0,
              f.irisd0, f.ens0, f.mns0, f.mw0, f.es0 / f.mw0, f.ens0 / f.mns0);
  // Adults: pupil distance ~6.3 cm vs mouth width ~5 cm; eye-nose ~4 cm vs nose-mouth ~1.5-2 cm.
  EXPECT_GT(f.es0 / f.mw0, 1.0);
  EXPECT_LT(f.es0 / f.mw0, 1.7);
  EXPECT_GT(f.ens0 / f.mns0, 1.3);
  EXPECT_LT(f.ens0 / f.mns0, 3.5);
  EXPECT_GT(f.irisd0, 0.05 * f.es0);
  EXPECT_LT(f.irisd0, 0.4 * f.es0);
  // Every FP of the skin is bound to a skin vertex (except explicit points).
  const int skin = l.face.find_mesh(MeshRole::kSkin);
  ASSERT_GE(skin, 0);
  for (FpId id : {FpId{2, 1}, FpId{2, 3}, FpId{8, 3}, FpId{8, 4}, FpId{10, 7}, FpId{10, 8}, FpId{2, 14}})
    EXPECT_EQ(l.face.fps[fp_dense_index(id)]->mesh, skin) << to_string(id);
}

INSTANTIATE_TEST_SUITE_P(All, SampleFace, ::testing::Values("song", "mediapipe", "cgal-head"));

TEST(SampleFaces, SongFapuAgainstItsXfaceFdp) {
  const Loaded l = load_sample("song");
  ASSERT_TRUE(l.report.has_fapu);
  const Fapu& f = l.report.fapu;
  // Stated in song.fdp: ES0 35.31, IRISD0 5.66, ENS0 25.58, MNS0 13.95, MW0 24.95.
  EXPECT_NEAR(f.es0, 35.31, 0.10 * 35.31);      // ours 32.72 (-7%): pupils = eyeball front vertices
  EXPECT_NEAR(f.irisd0, 5.66, 0.10 * 5.66);
  EXPECT_NEAR(f.ens0, 25.58, 0.10 * 25.58);
  EXPECT_NEAR(f.mw0, 24.95, 0.10 * 24.95);
  // MNS0 = 9.15.y - 2.2.y cannot reach 13.95 with song.fdp's own 2.2 (y -27.44)
  // unless 9.15 sat at y -13.49, above the nose tip (y -15.92): the stated value
  // is not the standard definition on these points (see README). Ours is the
  // standard one; check it is the distance from the placed 9.15 to 2.2.
  EXPECT_NEAR(f.mns0, l.face.fp_position({9, 15}).y - l.face.fp_position({2, 2}).y, 1e-6);
  EXPECT_LT(l.face.fp_position({9, 15}).y, l.face.fp_position({9, 3}).y);
  EXPECT_GT(l.face.fp_position({9, 15}).y, l.face.fp_position({8, 1}).y);
}

TEST(SampleFaces, SongTexturesAndMeshRoles) {
  const Loaded l = load_sample("song");
  EXPECT_EQ(l.face.meshes.size(), 10u);
  EXPECT_EQ(l.face.textures.size(), 8u);
  for (MeshRole r : {MeshRole::kSkin, MeshRole::kEyeLeft, MeshRole::kEyeRight, MeshRole::kTeethUpper, MeshRole::kTeethLower,
                     MeshRole::kTongue})
    EXPECT_GE(l.face.find_mesh(r), 0) << to_string(r);
  const Mesh& skin = l.face.meshes[static_cast<size_t>(l.face.find_mesh(MeshRole::kSkin))];
  EXPECT_GE(skin.texture, 0);
  EXPECT_EQ(skin.uvs.size(), skin.positions.size());
}

TEST(SampleFaces, FbaplayerFaceCommand) {
  const std::string out = std::string(FBA_BINARY_DIR) + "/test_sample_faces_fp.png";
  std::remove(out.c_str());
  const std::string face = (test::source_dir() / "samples/faces/mediapipe.glb").string();
  const test::CliRun r = test::run_fbaplayer("face " + test::quote(face) + " --fp-image " + test::quote(out) +
                                             " --size 256 > " + std::string(FBA_BINARY_DIR) +
                                             "/test_sample_faces_listing.txt");
  ASSERT_EQ(r.code, 0) << r.out;
  std::FILE* png = std::fopen(out.c_str(), "rb");
  ASSERT_NE(png, nullptr);
  unsigned char sig[8] = {};
  EXPECT_EQ(std::fread(sig, 1, 8, png), 8u);
  std::fclose(png);
  EXPECT_EQ(sig[1], 'P');
  std::FILE* listing = std::fopen((std::string(FBA_BINARY_DIR) + "/test_sample_faces_listing.txt").c_str(), "rb");
  ASSERT_NE(listing, nullptr);
  std::string text(4096, '\0');
  text.resize(std::fread(&text[0], 1, text.size(), listing));
  std::fclose(listing);
  EXPECT_NE(text.find("skin"), std::string::npos);
  EXPECT_NE(text.find("feature points: 62 of 84"), std::string::npos);
  // Bad input: exit code 1 (input rejected) with an error; missing file: 1.
  const test::CliRun bad = test::run_fbaplayer("face " + test::quote(test::source_dir() / "samples/faces/NOTICE"));
  EXPECT_EQ(bad.code, 1) << bad.out;
  EXPECT_NE(bad.out.find("error"), std::string::npos) << bad.out;
  const test::CliRun missing = test::run_fbaplayer("face /nonexistent/x.glb");
  EXPECT_EQ(missing.code, 1) << missing.out;
}

}  // namespace
}  // namespace fba
