// The three sample faces and their variants, for the evaluation tests and
// programs (muscle recognition, FAP fidelity, real streams).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::eval {

struct NamedFace {
  std::string name;  // "song", "mediapipe", "cgal-head"
  Face face;
};

// samples/faces/<name>.glb under `source_dir` (or under $FBA_SAMPLE_FACES when set).
std::vector<std::string> sample_face_names();
std::filesystem::path sample_face_path(const std::filesystem::path& source_dir, const std::string& name);

// True when every samples/faces/<name>.glb exists (tests skip, naming the
// missing file, until the sample faces are generated).
bool sample_faces_present(const std::filesystem::path& source_dir, std::string* missing = nullptr);

// A gtest parameter name for a face name ("cgal-head" -> "cgal_head"): use as
// INSTANTIATE_TEST_SUITE_P(..., ::testing::ValuesIn(sample_face_names()), face_param_name).
template <typename ParamInfo>
std::string face_param_name(const ParamInfo& info) {
  std::string n = info.param;
  for (char& ch : n)
    if (ch == '-') ch = '_';
  return n;
}

// Loads one / all sample faces (player::load_face). Errors as load_face's.
Status load_sample_face(const std::filesystem::path& source_dir, const std::string& name, Face* out);
Status load_sample_faces(const std::filesystem::path& source_dir, std::vector<NamedFace>* out);

}  // namespace fba::eval

// Skips a test while samples/faces/*.glb are not generated yet.
#define FBA_REQUIRE_SAMPLE_FACES()                                                          \
  do {                                                                                      \
    std::string fba_missing_face_;                                                          \
    if (!::fba::eval::sample_faces_present(FBA_SOURCE_DIR, &fba_missing_face_))             \
      GTEST_SKIP() << "sample face " << fba_missing_face_ << " missing (scripts/make_sample_faces.sh)"; \
  } while (0)
