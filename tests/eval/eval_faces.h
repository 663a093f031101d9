// The three sample faces and their variants, for the evaluation tests and
// programs (muscle recognition, FAP fidelity, real streams).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fba/face.h"
#include "fba/status.h"

namespace fba::eval {

struct NamedFace {
  std::string name;  // "song", "mediapipe", "cgal-head"
  Face face;
};

// samples/faces/<name>.glb under `source_dir`.
std::vector<std::string> sample_face_names();
std::filesystem::path sample_face_path(const std::filesystem::path& source_dir, const std::string& name);

// Loads one / all sample faces (player::load_face). Errors as load_face's.
Status load_sample_face(const std::filesystem::path& source_dir, const std::string& name, Face* out);
Status load_sample_faces(const std::filesystem::path& source_dir, std::vector<NamedFace>* out);

}  // namespace fba::eval
