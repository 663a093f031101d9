// libFuzzer harness for the face loaders (player/face_io.h load_face): the
// input is written to a temporary file with the extension FBA_FUZZ_FACE_EXT
// (".gltf": a GLB when it starts with "glTF", else glTF JSON) and loaded with
// the face check on. Built once per format (tests/fuzz/CMakeLists.txt). The
// loaders must never crash, hang or read out of bounds; errors are fine.
// A face that loads is checked for consistency (FP vertices inside their mesh,
// triangle indices inside the vertex array).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tests/fuzz/fuzz_face_common.h"

#ifndef FBA_FUZZ_FACE_EXT
#error "define FBA_FUZZ_FACE_EXT (\".gltf\", \".obj\", \".off\", \".wrl\")"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string ext = FBA_FUZZ_FACE_EXT;
  if (ext == ".gltf" && size >= 4 && std::string_view(reinterpret_cast<const char*>(data), 4) == "glTF") ext = ".glb";
  const std::string path = fba::fuzz::write_input(data, size, ext);
  fba::player::FaceLoadOptions options;
  options.require_fapu = false;
  fba::Face face;
  std::vector<std::string> warnings;
  if (fba::player::load_face(path, options, &face, &warnings).ok()) fba::fuzz::check_loaded_face(face);
  return 0;
}
