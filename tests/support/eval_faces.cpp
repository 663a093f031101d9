#include "tests/support/eval_faces.h"

#include <cstdlib>

#include "player/io/face_io.h"

namespace fba::eval {

std::vector<std::string> sample_face_names() { return {"song", "mediapipe", "cgal-head"}; }

std::filesystem::path sample_face_path(const std::filesystem::path& source_dir, const std::string& name) {
  if (const char* dir = std::getenv("FBA_SAMPLE_FACES")) return std::filesystem::path(dir) / (name + ".glb");
  return source_dir / "samples" / "faces" / (name + ".glb");
}

bool sample_faces_present(const std::filesystem::path& source_dir, std::string* missing) {
  for (const std::string& name : sample_face_names())
    if (!std::filesystem::exists(sample_face_path(source_dir, name))) {
      if (missing) *missing = sample_face_path(source_dir, name).string();
      return false;
    }
  return true;
}

Status load_sample_face(const std::filesystem::path& source_dir, const std::string& name, Face* out,
                        std::vector<std::string>* warnings) {
  player::FaceLoadOptions options;
  Status s = player::load_face(sample_face_path(source_dir, name).string(), options, out, warnings);
  if (s) out->name = name;
  return s;
}

Status load_sample_faces(const std::filesystem::path& source_dir, std::vector<NamedFace>* out) {
  for (const std::string& name : sample_face_names()) {
    NamedFace f;
    f.name = name;
    if (Status s = load_sample_face(source_dir, name, &f.face); !s) return s;
    out->push_back(std::move(f));
  }
  return Status::success();
}

}  // namespace fba::eval
