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

// True when every samples/faces/<name>.glb exists.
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

// Loads one / all sample faces (player::load_face, default options; the face's
// name is set to `name`). The one sample-face loader of the tests. Errors as
// load_face's; its warnings go to `warnings` when given.
Status load_sample_face(const std::filesystem::path& source_dir, const std::string& name, Face* out,
                        std::vector<std::string>* warnings = nullptr);
Status load_sample_faces(const std::filesystem::path& source_dir, std::vector<NamedFace>* out);

}  // namespace fba::eval

// The sample faces are committed: a missing one fails the test (it never skips).
#define FBA_REQUIRE_SAMPLE_FACES()                                                          \
  do {                                                                                      \
    std::string fba_missing_face_;                                                          \
    ASSERT_TRUE(::fba::eval::sample_faces_present(FBA_SOURCE_DIR, &fba_missing_face_))      \
        << "sample face " << fba_missing_face_ << " missing (scripts/make_sample_faces.sh)"; \
  } while (0)
