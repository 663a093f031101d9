// FAP -> rig fidelity: every FAP 3-68 a face can show moves its FP by v x FAPU
// along its axis (within 10%, direction cosine >= 0.95), rotations turn by v x AU
// (within 5%), at +v and -v (v = a quarter of the default I range; + only for
// unidirectional FAPs). At the range extremes no skin triangle flips and no
// vertex moves more than 2x the target. Prints the table for both muscle
// variants and for muscles alone (deformers off), for the report.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "fba/mapping/build_rig.h"
#include "fba/mapping/animate.h"
#include "fba/mapping/fap_mapping.h"
#include "fba/rig/fold_test.h"
#include "tests/support/rig_test_faces.h"
#include "fba/muscles/muscle_table.h"

namespace fba {
namespace {

struct Measure {
  bool applicable = false;
  double target = 0;  // model units or radians, signed
  double moved = 0;   // along the axis (signed) or angle
  double cosine = 1;
  bool ok = false;
};

glm::dvec3 axis_vec(Axis a) {
  return a == Axis::kX ? glm::dvec3(1, 0, 0) : a == Axis::kY ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
}

// Signed rotation angle of p0 -> p1 about `axis` through `centre`.
double rotation_angle(glm::dvec3 p0, glm::dvec3 p1, glm::dvec3 centre, glm::dvec3 axis) {
  glm::dvec3 a = p0 - centre, b = p1 - centre;
  a -= glm::dot(a, axis) * axis;
  b -= glm::dot(b, axis) * axis;
  return std::atan2(glm::dot(glm::cross(a, b), axis), glm::dot(a, b));
}

Measure measure(const Face& face, const Rig& rig, RigFrame* frame, int n, double v) {
  Measure m;
  const FapInfo& info = fap_info(n);
  const FapDrive& d = rig.drives[n - 1];
  if (d.action == FapAction::kNone) return m;
  FapValues values;
  values.set(n, v);
  animate(rig, values, frame);
  if (info.motion == Motion::kRotation && info.axis != Axis::kNone) {
    const int j = d.joint;
    glm::dvec3 centre = rig.joints[j].pivot;
    // Probe: the FP when it lies on a mesh the joint moves, else the nose tip / any far vertex.
    int mesh = -1, vertex = -1;
    if (j == kJointHead) {
      mesh = rig.skin_mesh;
      vertex = rig.fp_vertex[fp_dense_index({9, 3})];
    } else {
      mesh = face.find_mesh(j == kJointEyeL ? MeshRole::kEyeLeft : MeshRole::kEyeRight);
      if (mesh < 0) return m;
      double best = -1;
      for (size_t i = 0; i < rig.neutral[mesh].size(); ++i) {
        const double z = rig.neutral[mesh][i].z;
        if (z > best || best < 0) {
          best = z;
          vertex = static_cast<int>(i);
        }
      }
    }
    if (mesh < 0 || vertex < 0) return m;
    m.applicable = true;
    m.target = v * rig.fapu.unit(info.unit) * info.sign;
    m.moved = rotation_angle(rig.neutral[mesh][vertex], frame->positions[mesh][vertex], centre, axis_vec(info.axis));
    m.ok = std::abs(m.moved - m.target) <= 0.05 * std::abs(m.target);
    return m;
  }
  if (info.motion != Motion::kTranslation) return m;
  const int dense = fp_dense_index(info.fp);
  const int mesh = rig.fp_mesh[dense], vertex = rig.fp_vertex[dense];
  if (mesh < 0 || vertex < 0) return m;
  m.applicable = true;
  const glm::dvec3 dir = static_cast<double>(info.sign) * axis_vec(info.axis);
  const glm::dvec3 disp = glm::dvec3(frame->positions[mesh][vertex]) - glm::dvec3(rig.neutral[mesh][vertex]);
  m.target = v * rig.fapu.unit(info.unit);
  m.moved = glm::dot(disp, dir);
  const double len = glm::length(disp);
  m.cosine = len > 0 ? glm::dot(disp, (v > 0 ? 1.0 : -1.0) * dir) / len : 0.0;
  m.ok = std::abs(m.moved - m.target) <= 0.1 * std::abs(m.target) && m.cosine >= 0.95;
  return m;
}

double quarter(int n) { return 0.25 * fap_info(n).i_max; }

struct Tally {
  int applicable = 0, ok = 0;
  std::string failures;
};

Tally run_fidelity(const std::string& name, const Face& face, const RigOptions& options, bool verbose) {
  Tally t;
  Rig rig;
  const Status s = build_rig(face, options, &rig);
  EXPECT_TRUE(s.ok()) << name << ": " << s.message;
  if (!s.ok()) return t;
  RigFrame frame = make_frame(rig);
  frame.limit_folds = false;  // the calibration of the fields (test_fap_fidelity also measures what the player shows)
  for (int n = 3; n <= kNumFaps; ++n) {
    if (fap_info(n).motion == Motion::kScale || n == 47) continue;  // checked elsewhere
    for (double sign : {+1.0, -1.0}) {
      if (sign < 0 && fap_info(n).unidirectional) continue;
      const double v = sign * quarter(n);
      const Measure m = measure(face, rig, &frame, n, v);
      if (!m.applicable) continue;
      ++t.applicable;
      if (m.ok) ++t.ok;
      else {
        char buf[160];
        std::snprintf(buf, sizeof buf, " %d%c(%.2f/%.2f cos %.2f)", n, sign > 0 ? '+' : '-', m.moved, m.target, m.cosine);
        t.failures += buf;
      }
      if (verbose)
        std::printf("%-10s FAP %2d %-22s v=%+8.1f target=%+9.5f moved=%+9.5f cos=%.3f %s\n", name.c_str(), n,
                    fap_info(n).name, v, m.target, m.moved, m.cosine, m.ok ? "ok" : "FAIL");
    }
  }
  return t;
}

TEST(FapMapping, EveryFapMovesItsFpAsTheStandardSays) {
  const auto faces = test::rig_test_faces();
  ASSERT_EQ(faces.size(), test::kNumSampleFaces);
  for (const auto& [name, face] : faces) {
    const Tally t = run_fidelity(name, face, RigOptions{}, true);
    std::printf("%s: %d/%d (FAP, sign) pass%s\n", name.c_str(), t.ok, t.applicable, t.failures.c_str());
    EXPECT_EQ(t.ok, t.applicable) << name << " fails:" << t.failures;
    EXPECT_GT(t.applicable, 60) << name;
  }
}

// Not a pass/fail criterion of the standard: how much muscles alone achieve,
// per variant, printed for the README, with today's figures as the floor
// (raise them when the muscles improve).
struct MusclesAloneFloor {
  const char* face;
  MuscleVariant variant;
  int min_ok;      // (FAP, sign) rows within 10% and cosine >= 0.95
  int min_driven;  // FAPs driven by muscle fields
};
constexpr MusclesAloneFloor kMusclesAloneFloor[] = {
#include "tests/data/muscles_alone_floor.inc"
};

TEST(FapMapping, MusclesAloneByVariant) {
  const auto faces = test::rig_test_faces();
  ASSERT_EQ(faces.size(), test::kNumSampleFaces);
  for (const auto& [name, face] : faces) {
    for (MuscleVariant variant : {MuscleVariant::kPaper, MuscleVariant::kCorrected}) {
      RigOptions o;
      o.variant = variant;
      o.deformers = false;
      const Tally t = run_fidelity(name, face, o, false);
      Rig rig;
      ASSERT_TRUE(build_rig(face, o, &rig).ok());
      int muscle_drives = 0;
      for (int n = 3; n <= kNumFaps; ++n)
        if (rig.drives[n - 1].action == FapAction::kFields) ++muscle_drives;
      std::printf("%-10s %-9s muscles only: %d FAPs driven, %d/%d (FAP, sign) within 10%% and cos >= 0.95\n",
                  name.c_str(), to_string(variant), muscle_drives, t.ok, t.applicable);
      std::printf("    {\"%s\", MuscleVariant::k%s, %d, %d},\n", name.c_str(),
                  variant == MuscleVariant::kPaper ? "Paper" : "Corrected", t.ok, muscle_drives);
      const MusclesAloneFloor* floor = nullptr;
      for (const MusclesAloneFloor& f : kMusclesAloneFloor)
        if (name == f.face && variant == f.variant) floor = &f;
      if (floor == nullptr) {
        ADD_FAILURE() << name << " " << to_string(variant) << ": no floor in tests/data/muscles_alone_floor.inc";
        continue;
      }
      EXPECT_GE(t.ok, floor->min_ok) << name << " " << to_string(variant) << ": muscles alone got worse";
      EXPECT_GE(muscle_drives, floor->min_driven) << name << " " << to_string(variant);
    }
  }
}

// Folds: count_flipped_skinned (fba/rig/fold_test.h), with its exclusions (a
// triangle closing an opening of the mesh must stretch or fold when the opening
// opens; slivers far below the mesh's resolution): not counted.

// Folds and explosions at `share` of every FAP's default I range; returns the failures.
std::string range_check(const std::string& name, const Face& face, double kExtremeShare);

// (FAP, sign) entries in range_check's text.
int entries(const std::string& failures) { return static_cast<int>(std::count(failures.begin(), failures.end(), '(')); }

// No single FAP folds a skin triangle (plain normal test, closing triangles
// excluded) or moves a vertex more than twice its target, at 0.1, 0.25, 0.5 and
// the whole of its default range, as animate() shows it (fold limiter on).
TEST(FapMapping, NoFoldOrExplosionAtAnyShareOfTheRange) {
  const auto faces = test::rig_test_faces();
  ASSERT_EQ(faces.size(), test::kNumSampleFaces);
  for (const auto& [name, face] : faces)
    for (double share : {0.1, 0.25, 0.5, 1.0}) {
      const std::string failures = range_check(name, face, share);
      EXPECT_EQ(entries(failures), 0) << name << " at " << share << " of the range:" << failures;
    }
}

std::string range_check(const std::string& name, const Face& face, double kExtremeShare) {
  {
    Rig rig;
    if (!build_rig(face, RigOptions{}, &rig).ok()) return "build failed";
    RigFrame frame = make_frame(rig);
    const Mesh& skin = face.meshes[rig.skin_mesh];
    const double min_edge = fold_min_edge(rig.neutral[rig.skin_mesh], skin.triangles);
    std::string failures;
    for (int n = 3; n <= kNumFaps; ++n) {
      const FapInfo& info = fap_info(n);
      if (rig.drives[n - 1].action == FapAction::kNone || info.motion == Motion::kHighLevel) continue;
      for (double sign : {+1.0, -1.0}) {
        if (sign < 0 && info.unidirectional) continue;
        FapValues values;
        values.set(n, sign * info.i_max * kExtremeShare);
        animate(rig, values, &frame);
        const int flips = count_flipped_skinned(rig, frame.pose, rig.skin_mesh, frame.positions[rig.skin_mesh],
                                                skin.triangles, min_edge);
        double max_move = 0;
        for (size_t v = 0; v < skin.positions.size(); ++v)
          max_move = std::max(max_move, static_cast<double>(glm::length(frame.positions[rig.skin_mesh][v] -
                                                                        rig.neutral[rig.skin_mesh][v])));
        const double target = info.i_max * kExtremeShare * rig.fapu.unit(info.unit);
        const bool explode = info.motion == Motion::kTranslation && max_move > 2.0 * target;
        if (flips > 0 || explode) {
          char buf[128];
          std::snprintf(buf, sizeof buf, " %d%c(flips %d, max %.3g vs target %.3g%s)", n, sign > 0 ? '+' : '-', flips,
                        max_move, target, explode ? " EXPLODES" : "");
          failures += buf;
        }
      }
    }
    int count = 0;
    for (char c : failures) count += c == '(';
    std::printf("%s at %.2f of the I range: %d (FAP, sign) fold or explode%s\n", name.c_str(), kExtremeShare, count,
                failures.c_str());
    return failures;
  }
}

TEST(FapMapping, TableCoversEveryLowLevelFap) {
  for (int n = 3; n <= kNumFaps; ++n) {
    EXPECT_EQ(fap_rule(n).fap, n);
    EXPECT_STRNE(fap_rule(n).positive, "") << n;
  }
}

// The muscle a rule's field name belongs to: the muscle of that name, or for an
// eyelid sphincter's half ("orbicularis_oculi_upper_l", rig.cpp) the split
// muscle "orbicularis_oculi_l" (ZoneCut::kEyelids). -1 when none.
int rule_muscle(const std::string& name) {
  const int direct = find_muscle(name.c_str());
  if (direct >= 0) return direct;
  for (const char* half : {"_upper", "_lower"}) {
    const size_t at = name.rfind(half);
    if (at == std::string::npos || at + std::strlen(half) + 2 != name.size()) continue;
    const std::string base = name.substr(0, at) + name.substr(at + std::strlen(half));
    const int m = find_muscle(base.c_str());
    if (m >= 0 && muscle_table(MuscleVariant::kCorrected)[m].cut == ZoneCut::kEyelids) return m;
  }
  return -1;
}

// Every name in the rule table is a muscle of the muscle table (both variants:
// same names; eyelid halves of their sphincter) or one of the non-muscle
// drivers, "a+b" naming several muscles; a left FAP names no right muscle and
// vice versa.
TEST(FapMapping, RuleNamesAreMusclesOrKnownDrivers) {
  const std::vector<std::string> drivers = {"jaw", "head", "eye_l", "eye_r", "pupil_l", "pupil_r",
                                            "deformer", "tongue", "-"};
  int muscles_named = 0;
  for (int n = 3; n <= kNumFaps; ++n) {
    const FapRule& rule = fap_rule(n);
    const std::string fap_name = fap_info(n).name;
    const bool left = fap_name.find("_l_") != std::string::npos;
    const bool right = fap_name.find("_r_") != std::string::npos;
    for (const char* side : {rule.positive, rule.negative}) {
      std::string text = side;
      if (text.empty() || std::find(drivers.begin(), drivers.end(), text) != drivers.end()) continue;
      size_t start = 0;
      while (start <= text.size()) {
        const size_t plus = text.find('+', start);
        const std::string name = text.substr(start, plus == std::string::npos ? std::string::npos : plus - start);
        const int index = rule_muscle(name);
        EXPECT_GE(index, 0) << "FAP " << n << " " << fap_name << ": '" << name << "' is no muscle";
        if (index >= 0) {
          ++muscles_named;
          for (MuscleVariant v : {MuscleVariant::kPaper, MuscleVariant::kCorrected})
            EXPECT_EQ(std::string(muscle_table(v)[index].name), muscle_table(MuscleVariant::kCorrected)[index].name)
                << to_string(v);
          const bool ends_l = name.size() > 2 && name.compare(name.size() - 2, 2, "_l") == 0;
          const bool ends_r = name.size() > 2 && name.compare(name.size() - 2, 2, "_r") == 0;
          EXPECT_FALSE(left && ends_r) << "FAP " << n << " " << fap_name << " (left) drives " << name;
          EXPECT_FALSE(right && ends_l) << "FAP " << n << " " << fap_name << " (right) drives " << name;
        }
        if (plus == std::string::npos) break;
        start = plus + 1;
      }
    }
  }
  EXPECT_GE(muscles_named, 40);
}

TEST(FapMapping, NonFiniteValuesAreIgnored) {
  FBA_REQUIRE_SHARED();
  Face face;
  ASSERT_TRUE(test::load_mediapipe(&face));
  Rig rig;
  ASSERT_TRUE(build_rig(face, RigOptions{}, &rig).ok());
  RigFrame frame = make_frame(rig);
  FapValues values;
  values.set(12, std::nan(""));
  values.set(31, INFINITY);
  animate(rig, values, &frame);
  for (size_t v = 0; v < rig.neutral[rig.skin_mesh].size(); ++v)
    EXPECT_EQ(frame.positions[rig.skin_mesh][v], rig.neutral[rig.skin_mesh][v]);
}

}  // namespace
}  // namespace fba
