// Loading a glTF 2.0 file (JSON .gltf or binary .glb) into a tinygltf model:
// the one file read of the face and body glTF readers (gltf_face.h,
// body_gltf.h), which then interpret the model.
// Internal to player/io (the header exposes tinygltf types).
#pragma once

#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "fba/standard/status.h"

namespace fba::player {

// The extension of `path`, lower-cased (".glb", ".gltf"; "" when none).
std::string lower_extension(const std::string& path);

// Loads `path` with `loader` (set up by the caller, e.g. its image loader) as
// GLB when `binary`, else as glTF JSON. tinygltf's warnings go to `warnings`
// (when given) as "PATH: what". Errors: kIoError "PATH: cannot open (no such
// file)"; kSyntax "PATH: " + tinygltf's error (trailing newlines removed), or
// "PATH: cannot parse glTF" when it gives none, or "PATH: cannot parse glTF
// (what)" when tinygltf throws.
Status load_gltf_model(tinygltf::TinyGLTF* loader, const std::string& path, bool binary, tinygltf::Model* model,
                       std::vector<std::string>* warnings);

}  // namespace fba::player
