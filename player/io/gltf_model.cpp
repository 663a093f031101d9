// One glTF file read for the face and body readers. Based on: tinygltf's
// LoadASCIIFromFile / LoadBinaryFromFile (glTF 2.0 §4.4 for GLB).
#include "player/io/gltf_model.h"

#include <algorithm>
#include <cctype>
#include <exception>
#include <filesystem>

namespace fba::player {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Status load_gltf_model(tinygltf::TinyGLTF* loader, const std::string& path, bool binary, tinygltf::Model* model,
                       std::vector<std::string>* warnings) {
  if (!std::filesystem::exists(path)) return Status::error(Errc::kIoError, path + ": cannot open (no such file)");
  std::string err, warn;
  bool ok = false;
  try {
    ok = binary ? loader->LoadBinaryFromFile(model, &err, &warn, path)
                : loader->LoadASCIIFromFile(model, &err, &warn, path);
  } catch (const std::exception& e) {
    // tinygltf indexes some arrays with at(): e.g. a "scene" without "nodes"
    // throws std::out_of_range (found by fuzz_face_gltf).
    return Status::error(Errc::kSyntax, path + ": cannot parse glTF (" + e.what() + ")");
  }
  if (!warn.empty() && warnings) warnings->push_back(path + ": " + warn);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    return Status::error(Errc::kSyntax, path + ": " + (err.empty() ? std::string("cannot parse glTF") : err));
  }
  return Status::success();
}

}  // namespace fba::player
