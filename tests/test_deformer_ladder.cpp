// The calibration's fallback ladder (issue 15): when a (FAP, sign)'s muscle
// cannot serve and its plain region deformer stretches or folds the skin,
// calibrate_side (fba/mapping/fap_mapping.cpp) tries variants: widened (_w1,
// _w2), joined across the opening beside the FP (_j, _j2) and fold-relaxed
// (_f, _fn). This test measures which rung every drive term uses, on the three
// sample faces and their generated variants (tests/support/face_variants.h),
// prints the table (rung: the rows using it), and holds the number of
// (face, FAP, sign) rows per rung on the sample faces as a ratchet: a rung's
// count may only go down, and a rung no face uses any more is removed from the
// code (then its count here is 0 and stays 0).
//
// FBA_LADDER_NOTES=1 also prints the variants' drive notes of 41, 42, 61, 62.
//
// The rung is read from the field name (Builder::deformer / relaxed_deformer
// name them), so the verdict does not call the calibration's own choice logic.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "fba/standard/fap_table.h"
#include "tests/support/eval_faces.h"
#include "tests/support/face_variants.h"
#include "tests/support/random_seed.h"
#include "tests/support/shared_data.h"

namespace fba {
namespace {

// The rung of a field: "" for a muscle, "plain" for a plain deformer, else the
// suffixes after the axis ("w1", "w2_j", "w1_j2", "w1_j_f", ...).
std::string rung_of(const DisplacementField& f) {
  if (f.kind == FieldKind::kMuscle) return "";
  const std::string& n = f.name;
  if (n.rfind("deform_", 0) != 0) return "";  // pupils, tongue: not the ladder
  // deform_<group>.<index>_<axis>[_suffix...]
  const size_t fp_end = n.find('_', 7);
  if (fp_end == std::string::npos) return "plain";
  const size_t axis_end = n.find('_', fp_end + 1);
  if (axis_end == std::string::npos) return "plain";
  return n.substr(axis_end + 1);
}

// (rung -> rows "face FAP±[c]"), c marking a term that corrects a muscle drive.
using RungTable = std::map<std::string, std::set<std::string>>;

void add_rows(const std::string& face, const Rig& rig, RungTable* table) {
  for (int n = 3; n <= kNumFaps; ++n) {
    const FapDrive& d = rig.drives[n - 1];
    for (int s = 0; s < 2; ++s) {
      const auto& terms = s == 0 ? d.positive : d.negative;
      bool muscle = false;
      for (const FapTerm& t : terms) muscle |= rig.fields[t.field].kind == FieldKind::kMuscle;
      for (const FapTerm& t : terms) {
        const std::string r = rung_of(rig.fields[t.field]);
        if (r.empty() || r == "plain") continue;
        (*table)[r].insert(face + " " + std::to_string(n) + (s == 0 ? "+" : "-") + (muscle ? "c" : ""));
      }
    }
  }
  for (const FapGroup& g : rig.fap_groups)
    for (int c : g.corrector)
      if (c >= 0) {
        const std::string r = rung_of(rig.fields[c]);
        if (!r.empty() && r != "plain") (*table)[r].insert(face + " group corrector " + rig.fields[c].name);
      }
}

void print(const char* title, const RungTable& t) {
  std::printf("%s\n", title);
  for (const auto& [rung, rows] : t) {
    std::printf("  _%s (%zu):", rung.c_str(), rows.size());
    for (const std::string& r : rows) std::printf(" %s", r.c_str());
    std::printf("\n");
  }
}

// Rows per rung on the three sample faces, measured (ratchet bounds; a rung not
// listed must not be used). "w1": widened once; "w2": widened twice (last
// resort); "j"/"j2": joined across the opening (a lip corner, the cheek beside
// it, a brow over the upper lid / both lids); "f"/"fn": fold-relaxed.
// Measured after the nasalis became the compressor (Song's 61-/62- left _w2_j)
// and lowerlip's puff_cheek (w1 100 -> 98); w1 88 on main at session 8's start,
// 81 with brows2 and raise_nose 63 + off its deformer on the three faces (mouth2):
// the relaxed rungs (_f, _fn) and _w2_j2 serve only face variants.
// Re-measured on corners2 (the risorius at the modiolus: MediaPipe 53/54 +
// left _w1; the orbicularis oris through it: MediaPipe 6/7 - left _w2; the
// session-7 merges had already brought w1 to 88 and w2 to 6): w1 98 -> 86,
// w2 12 -> 4 (Song's corner stretch 6/7/53/54 + only).
const std::map<std::string, int> kSampleRowsPerRungBound = {
    // corners2: w1 81 -> 79 (MediaPipe 53/54 + by the risorius at the modiolus),
    // w2 12 -> 4 (MediaPipe 6/7 - by the orbicularis oris; Song's 6/7/53/54 + left).
    {"w1", 79}, {"w2", 4}, {"w1_j", 7}, {"w2_j", 1}, {"w1_j2", 1}, {"w2_j2", 0},
    {"w1_f", 0}, {"w1_fn", 0}, {"w1_j_f", 0}, {"w1_j_fn", 0}};

TEST(DeformerLadder, SampleFacesUseOnlyTheRungsMeasured) {
  FBA_REQUIRE_SAMPLE_FACES();
  RungTable table;
  for (const std::string& name : eval::sample_face_names()) {
    Face face;
    ASSERT_TRUE(eval::load_sample_face(FBA_SOURCE_DIR, name, &face));
    Rig rig;
    ASSERT_TRUE(build_rig(face, RigOptions{}, &rig));
    add_rows(name, rig, &table);
  }
  print("deformer ladder on the sample faces (c: corrector of a muscle drive):", table);
  for (const auto& [rung, rows] : table) {
    const auto it = kSampleRowsPerRungBound.find(rung);
    ASSERT_NE(it, kSampleRowsPerRungBound.end()) << "rung _" << rung << " is used but not expected";
    EXPECT_LE(static_cast<int>(rows.size()), it->second) << "rung _" << rung;
  }
}

// The variants (2 per vertex class and face, as the recognition test) print
// their table; they may use any rung the code has (a remeshed face is not
// tuned for), and the test fails only when a rig cannot be built.
TEST(DeformerLadder, VariantsTable) {
  FBA_REQUIRE_SAMPLE_FACES();
  const std::uint64_t seed = test::test_seed();
  std::printf("variant seed %llu (rerun with FBA_SEED=%llu)\n", static_cast<unsigned long long>(seed),
              static_cast<unsigned long long>(seed));
  std::vector<eval::NamedFace> faces;
  ASSERT_TRUE(eval::load_sample_faces(FBA_SOURCE_DIR, &faces));
  RungTable table;
  for (const eval::NamedFace& f : faces) {
    std::vector<FaceVariant> variants;
    ASSERT_TRUE(make_face_variants(f.face, 2, seed, ShapeChangeOptions{}, &variants));
    for (const FaceVariant& v : variants) {
      Rig rig;
      ASSERT_TRUE(build_rig(v.face, RigOptions{}, &rig)) << v.name;
      add_rows(v.name, rig, &table);
      if (std::getenv("FBA_LADDER_NOTES"))
        for (int n : {61, 62, 41, 42})
          std::printf("%s drive %d: %s\n", v.name.c_str(), n, rig.drives[n - 1].note.c_str());
    }
  }
  // Compact: per rung, "<base face> FAP±" and how many variants use it.
  std::printf("deformer ladder on the face variants (row xN: N of the 6 variants of that face):\n");
  for (const auto& [rung, rows] : table) {
    std::map<std::string, int> per;
    for (const std::string& r : rows) {
      const size_t slash = r.find('/'), space = r.rfind(' ');
      if (slash == std::string::npos || space == std::string::npos) continue;
      ++per[r.substr(0, slash) + " " + r.substr(space + 1)];
    }
    std::printf("  _%s (%zu):", rung.c_str(), rows.size());
    for (const auto& [row, k] : per) std::printf(" %s x%d", row.c_str(), k);
    std::printf("\n");
  }
}

}  // namespace
}  // namespace fba
