// The full muscle recognition run of issue 5: >= 50 variants of the three
// sample faces (6 per vertex class per face = 54), both muscle tables, the
// printed recognition table per muscle and class, and the failures.
// usage: recognition_full [per_class [seed [face...]]]   (defaults 6, 1, all three faces)
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "tests/support/face_variants.h"
#include "tests/support/eval_faces.h"
#include "tests/support/muscle_recognition.h"

int main(int argc, char** argv) {
  const int per_class = argc > 1 ? std::atoi(argv[1]) : 6;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  std::printf("variants: %d per class per face, seed %llu\n", per_class, static_cast<unsigned long long>(seed));
  std::vector<std::string> names;
  for (int i = 3; i < argc; ++i) names.push_back(argv[i]);
  if (names.empty()) names = fba::eval::sample_face_names();
  std::vector<fba::eval::NamedFace> faces;
  for (const std::string& name : names) {
    fba::eval::NamedFace f;
    f.name = name;
    if (fba::Status s = fba::eval::load_sample_face(FBA_SOURCE_DIR, name, &f.face); !s) {
      std::fprintf(stderr, "error: %s\n", s.message.c_str());
      return 1;
    }
    faces.push_back(std::move(f));
  }
  fba::eval::RecognitionTable corrected, paper;
  int count = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& f : faces) {
    std::vector<fba::FaceVariant> variants;
    if (fba::Status s = fba::make_face_variants(f.face, per_class, seed, fba::ShapeChangeOptions{}, &variants); !s) {
      std::fprintf(stderr, "error: %s\n", s.message.c_str());
      return 1;
    }
    for (const auto& v : variants) {
      ++count;
      std::printf("  %-36s %6d skin vertices\n", v.name.c_str(), fba::skin_vertex_count(v.face));
      for (fba::MuscleVariant mv : {fba::MuscleVariant::kCorrected, fba::MuscleVariant::kPaper}) {
        fba::RigOptions o;
        o.variant = mv;
        fba::eval::FaceRecognition r;
        if (fba::Status s = fba::eval::recognise(v.face, o, &r); !s) {
          std::fprintf(stderr, "error: %s: %s\n", v.name.c_str(), s.message.c_str());
          return 1;
        }
        (mv == fba::MuscleVariant::kCorrected ? corrected : paper).add(v.name, v.vertex_class, r);
      }
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\n%d variants in %.1f s\n\n", count, secs);
  std::printf("%s\n", corrected.format("Recognition, corrected key points (default):").c_str());
  std::printf("%s\n", paper.format("Recognition, the paper's Tables 1-2 as printed:").c_str());
  std::printf("Failures (corrected): %zu\n", corrected.failures.size());
  for (const auto& s : corrected.failures) std::printf("  %s\n", s.c_str());
  std::printf("Failures (paper): %zu\n", paper.failures.size());
  for (const auto& s : paper.failures) std::printf("  %s\n", s.c_str());
  return corrected.failures.empty() ? 0 : 3;
}
