// The muscles move the face (issue 15): every (FAP, sign) whose anatomy names a
// muscle (the paper's Table 1 and the rule table) gets its FP's on-axis motion
// from muscle fields, on every sample face.
//
// The verdict is computed by the tests (tests/support/muscle_share.h: gain x
// the field's delta at the FP, projected on the FAP's axis, summed by field
// kind), not by fap_drive_shares; the eval rows' muscle_share must agree with it.
// Not every row is muscle-driven yet: the count is a ratchet (today's figure as
// the bound) and DISABLED_EveryAnatomicalDriveIsMuscleDriven is the goal.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <glm/geometric.hpp>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "fba/eval/fap_fidelity.h"
#include "fba/mapping/animate.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "tests/support/eval_faces.h"
#include "tests/support/muscle_share.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

using test::anatomical_drives;

using Share = test::MuscleShare;
Share measure(const Face& face, const Rig& rig, int n, int sign) { return test::measure_muscle_share(face, rig, n, sign); }

// Muscle-driven (FAP, sign) rows per face after issue 15's first step (the lip
// corners: smile 12/13/59/60 +, frown 12/13/59/60 -, by zygomaticus major and
// depressor anguli oris on every face); the lids on every face, Song's since
// fba/muscles/eyelid_closure.h; lift_cheek 41/42 + by Cheek Sup as the cheek
// raiser (fba/muscles/muscle_table.cpp); the orbicularis oris reaching the
// corners: MediaPipe 53/54 -; risorius at the corner's height: MediaPipe 6/7 +,
// cgal-head 6/7/53/54 +; the nostril compressed (61/62 -) by the nasalis as
// its transverse part, on every face (MediaPipe's raise_nose 63+, driven by the
// printed nasalis with a 1.04 corrector, went back to its deformer). Before issue 15: Song 11, MediaPipe 25, cgal-head 12 of
// 49 (muscle_share.py). cgal-head 26 -> 28 when FAPs 8/9 - became levator labii
// superioris + zygomaticus minor, 28 -> 30 when puff_cheek 39/40 + pulled 5.1/5.2
// straight out (Cheek Inf/Center attached lateral of the cheek FP; lowerlip);
// frontalis raising the brows (fba/muscles/brow_zone.h): Song 33+/34+, cgal-head
// 33+..36+ (brows); Song +4, cgal-head +4: the orbicularis oris drawing the
// corners in along the mouth's width (kOrisAcross, branch lips): 6/7/53/54 -.
// Song 33 -> 37: 31+/32+/35+/36+ by frontalis inner/outer once the brow ramp
// also takes a pull straight up the face (brows2: correctors 0.02-0.11).
// raise_nose 63 + by levator labii superioris alaeque nasi (a 32nd/33rd row,
// not in the paper's 31; fba/muscles/muscle_table.cpp): +1 on every face (mouth2).
// A ratchet: raise these as rows become muscle-driven.
// MediaPipe +4 (corners2): 53/54 + by the risorius inserted at the modiolus,
// ½(2.4 + 8.3), instead of the inner corner 2.4, and 6/7 - by the orbicularis
// oris, its ring through the modioli instead of the outer corners.
const std::map<std::string, int> kMuscleDrivenFloor = {{"song", 38}, {"mediapipe", 45}, {"cgal-head", 41}};

// Twin (FAP, sign) pairs whose muscle drives are not mirrored today (a ratchet:
// one side falls back to its deformers where the other's muscle passes the
// fold check; Song 39/40+, cgal-head 55/56-).
const std::map<std::string, int> kUnmirroredTwinsBound = {{"song", 1}, {"mediapipe", 0}, {"cgal-head", 1}};

// Muscle-driven rows whose correctors (the deformers of the drive) move the FP
// by more than 20% of the on-axis target (issue 15: a corrector contributes at
// most 20%). A ratchet: today's counts (of Song 25, MediaPipe 39, cgal-head 26
// muscle-driven rows) as the bounds; lower them as drives need less correction.
// Song's went 16 -> 18 when lift_cheek 41/42 + became muscle-driven (its
// correctors 0.40/0.43); cgal-head's 11 -> 9 when the lids closed by
// eyelid_closure; cgal-head's 9 -> 11 when 8/9 - became muscle-driven (levator
// labii superioris + zygomaticus minor: correctors 0.26/0.23; they were
// deformer-driven and not counted); Song 18 -> 17 and MediaPipe 23 -> 21 when
// puff_cheek pulled straight out (40+ 0.50 -> 0.07; 39/40+ 0.67 -> 0.00);
// MediaPipe's 21 -> 20 when 63+ (corrector 1.04) left the nasalis; Song's
// 17 -> 15 and cgal-head's 11 -> 9 when Cheek Sup pulled 5.3/5.4 straight up
// (MuscleDef::vertical_pull: 41+/42+ correctors 0.40/0.43 and 0.30 -> 0.00);
// cgal-head's +4 when frontalis became the drive of 33+..36+ (brows branch:
// deformer rows before, 0% muscle; on cgal-head's sloping brow the pull leaves
// 0.65-1.04 of the target across the FAP's axis: its placed hairline points
// 11.2/11.3 sit on top of the skull, behind the brows).
constexpr double kCorrectorLimit = 0.2;
// MediaPipe 20 -> 18 and cgal-head 13 -> 10 when frontalis major/outer were
// attached straight above their insertions (brows2: 33/34 + 0.43 -> 0.17 and
// 0.65 -> 0.07/0.10; 35/36 + 0.43 -> 0.20 and 1.04 -> 0.31/0.10).
// MediaPipe 18 -> 19 when raise_nose 63 + became muscle-driven (levator labii
// superioris alaeque nasi, a deformer row before, 0% muscle; mouth2): its
// field turned into the skin's mean plane by at most 20°
// (fba/muscles/skin_plane.h) leaves the nose tip's back tilt to the Z
// corrector: 0.22 MediaPipe, 0.17 cgal-head, 0.06 Song (Waters' chord to
// 9.6/9.7: 0.6 / 1.04 / 1.5; attached straight above the ala: 0.38 / 0.54 /
// 0.39).
const std::map<std::string, int> kCorrectorOverLimitBound = {{"song", 15}, {"mediapipe", 19}, {"cgal-head", 10}};

class MuscleDrive : public ::testing::TestWithParam<std::string> {};

TEST_P(MuscleDrive, AnatomicalDrivesAreMuscleDriven) {
  Face face;
  ASSERT_TRUE(eval::load_sample_face(FBA_SOURCE_DIR, GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  std::vector<FapFidelityRow> rows;
  ASSERT_TRUE(evaluate_fap_fidelity(face, rig, &rows));
  int driven = 0, total = 0, over = 0;
  std::string low, corrected;
  for (const auto& [n, sign] : anatomical_drives()) {
    ++total;
    ASSERT_TRUE(face.has_fp(fap_info(n).fp)) << n;
    const Share s = measure(face, rig, n, sign);
    // The eval row reports the same share (a second computation of it).
    for (const FapFidelityRow& r : rows) {
      if (r.fap != n || (r.value > 0) != (sign > 0)) continue;
      ASSERT_TRUE(std::isfinite(r.muscle_share)) << "FAP " << n;
      EXPECT_NEAR(r.muscle_share, s.muscle, 1e-6) << "FAP " << n << (sign > 0 ? "+" : "-");
    }
    if (s.muscle >= 0.8) {
      ++driven;
      // A muscle drive's deformers are small correctors (issue: <= 20% of the
      // on-axis motion, measured; the worst is printed).
      std::printf("%s FAP %d%c muscle %.2f corrector %.2f\n", GetParam().c_str(), n, sign > 0 ? '+' : '-', s.muscle,
                  s.corrector);
      if (s.corrector > kCorrectorLimit) {
        ++over;
        char buf[48];
        std::snprintf(buf, sizeof buf, " %d%c(%.2f)", n, sign > 0 ? '+' : '-', s.corrector);
        corrected += buf;
      }
    } else {
      char buf[48];
      std::snprintf(buf, sizeof buf, " %d%c(%.2f)", n, sign > 0 ? '+' : '-', s.muscle);
      low += buf;
    }
  }
  std::printf("%s: %d/%d (FAP, sign) muscle-driven; not yet:%s\n", GetParam().c_str(), driven, total, low.c_str());
  EXPECT_EQ(total, 49);
  EXPECT_GE(driven, kMuscleDrivenFloor.at(GetParam())) << "not muscle-driven:" << low;
  std::printf("%s: %d muscle-driven rows with correctors > %.0f%%:%s\n", GetParam().c_str(), over,
              100 * kCorrectorLimit, corrected.c_str());
  EXPECT_LE(over, kCorrectorOverLimitBound.at(GetParam())) << "correctors > 20%:" << corrected;
}

// A blink closes the eye (issue 15: the orbicularis oculi halves close the lids
// until 3.1 meets 3.3, with the eyeball covered): FAPs 19-22 at the values that
// make the lid FPs meet (19 + 21 = 1024 IRISD, the upper lid travelling 70%)
// cover the eyeball along the whole opening, not only at the FPs, without the
// fold limiter stepping in. Seen from the front (rays along +Z, the view of the
// renders), an eyeball vertex facing the viewer is covered when a skin triangle
// lies in front of it. In the neutral pose many are uncovered (Song: 19 of 51
// per eye; the check can fail: on main, where Song's lids were deformer-driven,
// the blink showed the eyeball's white along the opening); after the blink at
// most 10% may be (measured: 3 and 2 of 51, on the line where the margins meet).
// Faces without eyeball meshes (MediaPipe, cgal-head) check the limiter only.
int uncovered_eyeball_vertices(const Rig& rig, const std::vector<std::vector<glm::vec3>>& pos, int eye, int* facing) {
  const std::vector<glm::vec3>& e = pos[eye];
  const std::vector<glm::vec3>& sk = pos[rig.skin_mesh];
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& q : e) {
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  const glm::vec3 centre = 0.5f * (lo + hi);
  // Skin triangles whose front-view box overlaps the eyeball's.
  std::vector<glm::uvec3> near;
  for (const glm::uvec3& t : rig.triangles[rig.skin_mesh]) {
    const glm::vec3 a = sk[t.x], b = sk[t.y], c = sk[t.z];
    if (std::max({a.x, b.x, c.x}) < lo.x || std::min({a.x, b.x, c.x}) > hi.x) continue;
    if (std::max({a.y, b.y, c.y}) < lo.y || std::min({a.y, b.y, c.y}) > hi.y) continue;
    near.push_back(t);
  }
  int uncovered = 0;
  *facing = 0;
  for (const glm::vec3& q : e) {
    const glm::vec3 n = q - centre;
    if (!(n.z > 0.5f * glm::length(n))) continue;  // facing the viewer
    ++*facing;
    bool covered = false;
    for (const glm::uvec3& t : near) {
      const glm::dvec2 a(sk[t.x]), b(sk[t.y]), c(sk[t.z]), p(q);
      const double d = (b.y - c.y) * (a.x - c.x) + (c.x - b.x) * (a.y - c.y);
      if (!(std::abs(d) > 0.0)) continue;
      const double l1 = ((b.y - c.y) * (p.x - c.x) + (c.x - b.x) * (p.y - c.y)) / d;
      const double l2 = ((c.y - a.y) * (p.x - c.x) + (a.x - c.x) * (p.y - c.y)) / d;
      const double l3 = 1.0 - l1 - l2;
      if (l1 < 0 || l2 < 0 || l3 < 0) continue;
      const double z = l1 * sk[t.x].z + l2 * sk[t.y].z + l3 * sk[t.z].z;
      if (z > q.z) {
        covered = true;
        break;
      }
    }
    if (!covered) {
      ++uncovered;
      if (std::getenv("FBA_BLINK_DEBUG")) std::printf("  uncovered eyeball vertex (%.2f %.2f %.2f)\n", q.x, q.y, q.z);
    }
  }
  return uncovered;
}

TEST_P(MuscleDrive, BlinkCoversTheEyeballs) {
  Face face;
  ASSERT_TRUE(eval::load_sample_face(FBA_SOURCE_DIR, GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  FapValues values;
  values.value[19 - 1] = values.value[20 - 1] = 717;
  values.value[21 - 1] = values.value[22 - 1] = 307;
  RigFrame frame = make_frame(rig);
  animate(rig, values, &frame);
  EXPECT_EQ(frame.fold.fields_limited, 0) << "the limiter scaled the blink back to " << frame.fold.min_scale;
  for (const MeshRole role : {MeshRole::kEyeLeft, MeshRole::kEyeRight}) {
    const int eye = face.find_mesh(role);
    if (eye < 0) {
      std::printf("%s: no eyeball mesh (role %d), coverage not measured\n", GetParam().c_str(), static_cast<int>(role));
      continue;
    }
    int facing0 = 0, facing = 0;
    const int open0 = uncovered_eyeball_vertices(rig, rig.neutral, eye, &facing0);
    const int open = uncovered_eyeball_vertices(rig, frame.positions, eye, &facing);
    std::printf("%s %s: eyeball vertices facing the viewer uncovered: neutral %d of %d, blink %d\n",
                GetParam().c_str(), face.meshes[eye].name.c_str(), open0, facing0, open);
    EXPECT_GT(open0, facing0 / 10) << "the neutral eye should be open";
    EXPECT_LE(open, facing / 10) << face.meshes[eye].name;
  }
}

// The goal of issue 15 (not met yet: see the ratchet above and README "Known gaps").
TEST_P(MuscleDrive, DISABLED_EveryAnatomicalDriveIsMuscleDriven) {
  Face face;
  ASSERT_TRUE(eval::load_sample_face(FBA_SOURCE_DIR, GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  for (const auto& [n, sign] : anatomical_drives())
    EXPECT_GE(measure(face, rig, n, sign).muscle, 0.8) << "FAP " << n << (sign > 0 ? "+" : "-");
}

// Twin FAPs (left/right) get mirrored drives: the same kinds of fields (names
// mirrored _l <-> _r) and, for their muscle terms, gains within 5%.
TEST_P(MuscleDrive, TwinsAreMirrored) {
  Face face;
  ASSERT_TRUE(eval::load_sample_face(FBA_SOURCE_DIR, GetParam(), &face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
  auto mirrored = [](std::string name) {
    for (auto [a, b] : {std::pair<const char*, const char*>{"_l", "_r"}, {"_r", "_l"}}) {
      const size_t at = name.rfind(a);
      if (at != std::string::npos && at + 2 == name.size()) return name.substr(0, at) + b;
    }
    return name;
  };
  int pairs = 0, mismatched = 0;
  std::string bad;
  for (int n : {6, 8, 10, 12, 19, 21, 31, 33, 35, 37, 39, 41, 53, 55, 57, 59, 61}) {
    const int twin = n + 1;
    for (int sign : {1, -1}) {
      const auto& a = sign > 0 ? rig.drives[n - 1].positive : rig.drives[n - 1].negative;
      const auto& b = sign > 0 ? rig.drives[twin - 1].positive : rig.drives[twin - 1].negative;
      std::map<std::string, double> ma, mb;
      for (const FapTerm& t : a)
        if (rig.fields[t.field].kind == FieldKind::kMuscle) ma[mirrored(rig.fields[t.field].name)] = t.gain;
      for (const FapTerm& t : b)
        if (rig.fields[t.field].kind == FieldKind::kMuscle) mb[rig.fields[t.field].name] = t.gain;
      if (ma.empty() && mb.empty()) continue;
      ++pairs;
      bool same = ma.size() == mb.size();
      for (const auto& [name, gain] : ma) {
        auto it = mb.find(name);
        if (it == mb.end() || std::abs(it->second - gain) > 0.05 * std::max(std::abs(gain), std::abs(it->second)))
          same = false;
      }
      if (!same) {
        ++mismatched;
        bad += " " + std::to_string(n) + "/" + std::to_string(twin) + (sign > 0 ? "+" : "-");
      }
    }
  }
  std::printf("%s: %d twin pairs with muscle drives, %d not mirrored:%s\n", GetParam().c_str(), pairs, mismatched,
              bad.c_str());
  EXPECT_GT(pairs, 0);
  EXPECT_LE(mismatched, kUnmirroredTwinsBound.at(GetParam())) << bad;
}

INSTANTIATE_TEST_SUITE_P(SampleFaces, MuscleDrive, ::testing::ValuesIn(eval::sample_face_names()),
                         eval::face_param_name<::testing::TestParamInfo<std::string>>);

}  // namespace
}  // namespace fba
