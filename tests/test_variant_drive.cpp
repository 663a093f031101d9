// The muscles drive the face on faces we have not seen (issue 15: "on all three
// sample faces and on the generated face variants"; "a face where a muscle
// cannot act gets a clear note, not a silent fallback").
//
// Each sample face's variants (tests/support/face_variants: the three vertex
// classes, remeshed and shape-changed) and a low-poly remesh of it (the skin
// decimated towards 400 vertices, like the 1980s faces of a few hundred) get
// their rig built, and for every anatomical (FAP, sign) row
// (tests/support/muscle_share.h, measured here, not by the code under test):
//   - each variant keeps a floor of muscle-driven rows (a ratchet: today's
//     least count over the variants of a face); the rows a variant loses
//     against its base face are printed;
//   - a row that is not muscle-driven says why in the rig's drive note (the
//     muscle and "folds ..." / "unusable here ..." in brackets), never a bare
//     deformer;
//   - every measurable single FAP at its test value moves its FP within 10%,
//     cosine >= 0.95 (fba/eval/fap_fidelity rows; failures counted against a
//     ratchet).
// Variant seeds come from FBA_SEED (default 1, the seed the bounds were
// measured with; printed).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "fba/eval/fap_fidelity.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "tests/support/eval_faces.h"
#include "tests/support/face_variants.h"
#include "tests/support/muscle_share.h"
#include "tests/support/random_seed.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

std::uint64_t variant_seed() { return test::seed_or(1); }

struct DriveCount {
  int driven = 0;
  std::string low;                        // rows not muscle-driven: " 6+ 7+"
  std::string unexplained;                // of those, rows whose drive note gives no reason
  std::map<std::string, bool> is_driven;  // row name -> muscle-driven
};

DriveCount count_drives(const Face& face, const Rig& rig) {
  DriveCount c;
  for (const auto& [n, sign] : test::anatomical_drives()) {
    const std::string row = test::row_name(n, sign);
    const bool driven = face.has_fp(fap_info(n).fp) &&
                        test::measure_muscle_share(face, rig, n, sign).muscle >= test::kMuscleDrivenShare;
    c.is_driven[row] = driven;
    if (driven) {
      ++c.driven;
      continue;
    }
    c.low += " " + row;
    // A reason names what could not act: "[risorius_l folds a triangle ...]",
    // "[nasalis_l unusable here (...)]", or the FP/muscle the face lacks.
    const std::string note = fap_drive_note(rig, n, sign);
    if (note.find('[') == std::string::npos && note.find("no ") == std::string::npos)
      c.unexplained += " " + row + " (\"" + note + "\")";
  }
  return c;
}

struct FidelityCount {
  int measured = 0, failed = 0;
  std::string bad;
};

FidelityCount count_fidelity(const Face& face, const Rig& rig) {
  FidelityCount f;
  std::vector<FapFidelityRow> rows;
  if (!evaluate_fap_fidelity(face, rig, &rows)) {
    f.failed = -1;
    return f;
  }
  for (const FapFidelityRow& r : rows) {
    // Shown rows without an axis (pupil dilation, tongue roll, nose bend)
    // have no target to compare with.
    if (!r.shown || r.target == 0.0) continue;
    ++f.measured;
    // The verdict here, not the row's `ok`: within 10% of the target (5% for
    // an angle) and cosine >= 0.95.
    const double tolerance = fap_info(r.fap).motion == Motion::kTranslation ? 0.10 : 0.05;
    const bool ok = std::abs(r.moved - r.target) <= tolerance * std::abs(r.target) && r.cosine >= 0.95;
    if (!ok) {
      ++f.failed;
      char buf[128];
      std::snprintf(buf, sizeof buf, " %s(%.3g/%.3g cos %.2f, %d folded)",
                    test::row_name(r.fap, r.value > 0 ? 1 : -1).c_str(), r.moved, r.target, r.cosine,
                    r.folded);
      f.bad += buf;
    }
  }
  return f;
}

// Muscle-driven rows on every variant of a face, at least (over the default
// variants, seed 1), and single-FAP fidelity rows failing on a variant, at
// most. Ratchets: today's figures (base faces: Song 25, MediaPipe 39, cgal-head
// 26 of 49). Measured on the session-7 main: Song loses lids 19-22+ on some variants and
// 10-/11- on the decimated ones; MediaPipe's subdivided variants lose the brows
// 33-36+ (frontalis folds the finer skin), 53-/54-, 63+, 6/7+, 8/9-; cgal-head's
// decimated variants lose the midlip rows 4-/5-/51- and 10-/11-/56-. Fidelity:
// shift_jaw (15) is limited to 30-80% of its target on the subdivided variants
// of MediaPipe and cgal-head (the fold limiter scales the jaw back: 1-5 small
// triangles at the lip corner the jaw moves towards fold) and on Song's
// decimated ones; Song's subdivided ones folded too until the jaw's weight
// smoothing took its step count from the geometry (fba/rig/jaw.cpp). Song's
// decimated variants also fail 10+ (raise_b_lip_lm), 64- (bend_nose) and 68-
// (pull_r_ear): one folded triangle each. Floors measured on main with the
// session-7 branches merged (nose, lowerlip, brows, lips): Song 32, MediaPipe 38,
// cgal-head 33 (base faces 33 / 40 / 40); +1 each when raise_nose 63 + became
// muscle-driven (levator labii superioris alaeque nasi, kept on every variant:
// 33 / 39 / 34, mouth2).
// MediaPipe 39 -> 41 on corners2 (the risorius and the orbicularis oris through
// the modiolus: 53/54 +, 6/7 -; its subdivided variants lose 6/7/53/54 +).
const std::map<std::string, int> kVariantMuscleDrivenFloor = {{"song", 33}, {"mediapipe", 41}, {"cgal-head", 34}};
const std::map<std::string, int> kVariantFidelityFailBound = {
    {"song", 5}, {"mediapipe", 2}, {"cgal-head", 2}};
// The low-poly remesh: muscle-driven rows (Song 41 and cgal-head 42: more than
// on the base face, fewer small triangles to fold; MediaPipe 38, loses 53-/54-)
// and failing fidelity rows (Song: 10+, 11+, 68-). Song 41 -> 40 (brows2): its
// inner frontalis now ramps from the lid to the brow line as on the base face
// (where it made 31+/32+/35+/36+ muscle-driven, 33 -> 37); on the 400-vertex
// remesh the ramp spans about one edge beside the left inner eye corner, the
// fold relaxation takes that field to its floor and 4.1 gets 27% of its peak
// (31+ back to its deformer; 32+ stays muscle-driven); +1 each with 63 + (mouth2).
// MediaPipe 39 -> 41 on corners2 (53/54 + by the risorius at the modiolus).
const std::map<std::string, int> kLowPolyMuscleDrivenFloor = {{"song", 41}, {"mediapipe", 41}, {"cgal-head", 43}};
const std::map<std::string, int> kLowPolyFidelityFailBound = {
    {"song", 3}, {"mediapipe", 0}, {"cgal-head", 0}};

// Rows muscle-driven on `ref` but not in `c` (their count; the rows appended to *rows).
int rows_lost(const DriveCount& ref, const DriveCount& c, std::string* rows) {
  int lost = 0;
  for (const auto& [row, driven] : ref.is_driven)
    if (driven && !c.is_driven.at(row)) {
      ++lost;
      *rows += " " + row;
    }
  return lost;
}

class VariantDrive : public ::testing::TestWithParam<std::string> {};

// The sample face `name` and its rows.
::testing::AssertionResult load_base(const std::string& name, Face* base, DriveCount* ref) {
  if (Status s = eval::load_sample_face(FBA_SOURCE_DIR, name, base); !s)
    return ::testing::AssertionFailure() << name << ": " << s.message;
  Rig rig;
  if (Status s = build_rig(*base, RigOptions{}, &rig); !s)
    return ::testing::AssertionFailure() << name << ": " << s.message;
  *ref = count_drives(*base, rig);
  return ::testing::AssertionSuccess();
}

TEST_P(VariantDrive, MuscleDrivesHoldOnVariants) {
  Face base;
  DriveCount ref;
  ASSERT_TRUE(load_base(GetParam(), &base, &ref));
  const std::uint64_t seed = variant_seed();
  std::printf("%s: %d/49 muscle-driven on the base face; variant seed %llu (FBA_SEED)\n", GetParam().c_str(),
              ref.driven, static_cast<unsigned long long>(seed));
  std::vector<FaceVariant> variants;
  ASSERT_TRUE(make_face_variants(base, 2, seed, ShapeChangeOptions{}, &variants));
  int least_driven = 49, worst_failed = 0;
  for (const FaceVariant& v : variants) {
    Rig rig;
    const Status s = build_rig(v.face, RigOptions{}, &rig);
    ASSERT_TRUE(s) << v.name << ": " << s.message;
    const DriveCount c = count_drives(v.face, rig);
    std::string lost_rows;
    rows_lost(ref, c, &lost_rows);
    const FidelityCount f = count_fidelity(v.face, rig);
    ASSERT_GE(f.failed, 0) << v.name << ": evaluation failed";
    std::printf("%s (%d skin vertices): %d/49 muscle-driven, lost:%s; fidelity %d/%d off:%s\n",
                v.name.c_str(), skin_vertex_count(v.face), c.driven, lost_rows.c_str(), f.measured - f.failed,
                f.measured, f.bad.c_str());
    EXPECT_EQ(c.unexplained, "") << v.name << ": rows not muscle-driven without a reason";
    least_driven = std::min(least_driven, c.driven);
    worst_failed = std::max(worst_failed, f.failed);
  }
  std::printf("%s: least muscle-driven on a variant %d/49, most failed fidelity rows %d\n", GetParam().c_str(),
              least_driven, worst_failed);
  EXPECT_GE(least_driven, kVariantMuscleDrivenFloor.at(GetParam()));
  EXPECT_LE(worst_failed, kVariantFidelityFailBound.at(GetParam()));
}

TEST_P(VariantDrive, LowPolyFaceExplainsEveryDeformerRow) {
  Face base;
  DriveCount ref;
  ASSERT_TRUE(load_base(GetParam(), &base, &ref));
  Face low;
  bool reached = false;
  ASSERT_TRUE(decimate_skin(base, 400, &low, &reached));
  Rig rig;
  const Status s = build_rig(low, RigOptions{}, &rig);
  ASSERT_TRUE(s) << s.message;
  const DriveCount c = count_drives(low, rig);
  std::string lost_rows;
  rows_lost(ref, c, &lost_rows);
  const FidelityCount f = count_fidelity(low, rig);
  ASSERT_GE(f.failed, 0) << "evaluation failed";
  std::printf(
      "%s low-poly (%d skin vertices%s): %d/49 muscle-driven, lost:%s, not:%s; fidelity %d/%d off:%s\n",
      GetParam().c_str(), skin_vertex_count(low), reached ? "" : ", 400 not reached", c.driven,
      lost_rows.c_str(), c.low.c_str(), f.measured - f.failed, f.measured, f.bad.c_str());
  EXPECT_LT(skin_vertex_count(low), skin_vertex_count(base));
  EXPECT_EQ(c.unexplained, "") << "rows not muscle-driven without a reason";
  EXPECT_GE(c.driven, kLowPolyMuscleDrivenFloor.at(GetParam())) << "lost:" << lost_rows;
  EXPECT_LE(f.failed, kLowPolyFidelityFailBound.at(GetParam())) << f.bad;
}

INSTANTIATE_TEST_SUITE_P(SampleFaces, VariantDrive, ::testing::ValuesIn(eval::sample_face_names()),
                         eval::face_param_name<::testing::TestParamInfo<std::string>>);

}  // namespace
}  // namespace fba
