// Muscle recognition and jaw checks (issue 5) over variants of the three
// sample faces, for the corrected muscle table (must pass everywhere) and the
// paper's table as printed (reported only). A sample of the variants keeps this
// to seconds; tests/bench/recognition_full runs >= 50 variants.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "tests/support/face_variants.h"
#include "tests/support/eval_faces.h"
#include "tests/support/shared_data.h"
#include "tests/support/muscle_recognition.h"
#include "tests/support/random_seed.h"

namespace fba {
namespace {

std::uint64_t test_seed() { return test::seed_or(1); }

struct Tables {
  eval::RecognitionTable corrected, paper;
  bool ready = false;
  std::string error;
};

// Computed once for all tests of this file.
const Tables& tables() {
  static Tables t = [] {
    Tables r;
    const std::uint64_t seed = test_seed();
    std::printf("muscle recognition: variant seed %llu (set FBA_SEED to change)\n",
                static_cast<unsigned long long>(seed));
    std::vector<eval::NamedFace> faces;
    if (Status s = eval::load_sample_faces(fba::test::source_dir(), &faces); !s) {
      r.error = s.message;
      return r;
    }
    for (const eval::NamedFace& f : faces) {
      std::vector<FaceVariant> variants;
      if (Status s = make_face_variants(f.face, 2, seed, ShapeChangeOptions{}, &variants); !s) {
        r.error = s.message;
        return r;
      }
      for (const FaceVariant& v : variants) {
        for (MuscleVariant mv : {MuscleVariant::kCorrected, MuscleVariant::kPaper}) {
          RigOptions options;
          options.variant = mv;
          eval::FaceRecognition rec;
          if (Status s = eval::recognise(v.face, options, &rec); !s) {
            r.error = v.name + ": " + s.message;
            return r;
          }
          (mv == MuscleVariant::kCorrected ? r.corrected : r.paper).add(v.name, v.vertex_class, rec);
        }
      }
    }
    std::printf("%s", r.corrected.format("Recognition, corrected key points (default):").c_str());
    std::printf("%s", r.paper.format("Recognition, the paper's Tables 1-2 as printed:").c_str());
    r.ready = true;
    return r;
  }();
  return t;
}

// Issue 5's target: every muscle recognised in every vertex class (here on 2
// variants per class and face; tests/bench/recognition_full runs 6).
TEST(MuscleRecognition, CorrectedTableRecognisesEveryMuscleInEveryClass) {
  FBA_REQUIRE_SAMPLE_FACES();
  const Tables& t = tables();
  ASSERT_TRUE(t.ready) << t.error;
  for (int i = 0; i < kNumMuscles; ++i)
    for (int c = 0; c < kNumVertexClasses; ++c) {
      EXPECT_GT(t.corrected.total[i][c], 0);
      EXPECT_EQ(t.corrected.passed[i][c], t.corrected.total[i][c])
          << muscle_table(MuscleVariant::kCorrected)[i].name << " in class " << to_string(static_cast<VertexClass>(c));
    }
  int shown = 0;
  for (const std::string& f : t.corrected.failures)
    if (f.find(": jaw:") == std::string::npos && shown++ < 60) ADD_FAILURE() << f;
}

// cgal-head's closed mouth is cut open when it is loaded (fba/face/mouth_cut.h), so
// its jaw opens the lips like the other faces'.
TEST(MuscleRecognition, JawOpensTheLowerFaceOnly) {
  FBA_REQUIRE_SAMPLE_FACES();
  const Tables& t = tables();
  ASSERT_TRUE(t.ready) << t.error;
  for (int c = 0; c < kNumVertexClasses; ++c)
    EXPECT_EQ(t.corrected.jaw_passed[c], t.corrected.jaw_total[c]) << to_string(static_cast<VertexClass>(c));
  for (const std::string& f : t.corrected.failures)
    if (f.find(": jaw:") != std::string::npos) ADD_FAILURE() << f;
}

// The paper's Tables 1-2 as printed have known defects (README): the harness
// must keep finding them, or it has stopped being able to fail. With the
// default variant seed, at least kPaperFailingCells (muscle, vertex class)
// cells fail for the paper's table (today's figure), while the corrected table
// passes them all (CorrectedTableRecognisesEveryMuscleInEveryClass).
TEST(MuscleRecognition, PaperTableDefectsAreFound) {
  FBA_REQUIRE_SAMPLE_FACES();
  const Tables& t = tables();
  ASSERT_TRUE(t.ready) << t.error;
  constexpr int kPaperFailingCells = 12;  // measured: zygomaticus major and depressor anguli oris, both sides, 3 classes
  int total = 0, failing_cells = 0;
  std::string failing;
  for (int i = 0; i < kNumMuscles; ++i)
    for (int c = 0; c < kNumVertexClasses; ++c) {
      total += t.paper.total[i][c];
      if (t.paper.passed[i][c] < t.paper.total[i][c]) {
        ++failing_cells;
        failing += std::string(" ") + muscle_table(MuscleVariant::kPaper)[i].name + "/" +
                   to_string(static_cast<VertexClass>(c));
      }
    }
  std::printf("paper table: %d of %d (muscle, class) cells fail:%s\n", failing_cells, kNumMuscles * kNumVertexClasses,
              failing.c_str());
  EXPECT_EQ(total, kNumMuscles * 18);
  if (test_seed() == 1) {
    EXPECT_GE(failing_cells, kPaperFailingCells) << "the recognition harness no longer finds the paper's defects";
  }
  EXPECT_GT(failing_cells, 0) << "the recognition harness finds no defect in the paper's table";
}

}  // namespace
}  // namespace fba
