// libFuzzer harness for a face file together with its FDP sidecar, through
// load_face(path, {fdp_path}): the input is a mesh, a line "#fdp", and the
// sidecar. The mesh is VRML when it starts with "#VRML", else OBJ; the sidecar
// is fba FDP JSON when its first non-blank character is '{', else Xface .fdp
// XML. Errors are fine; crashes, hangs and out-of-bounds reads are not, and a
// face that loads must be consistent (FP vertices inside their mesh).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tests/fuzz/fuzz_face_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const std::string_view separator = "\n#fdp\n";
  const std::size_t cut = in.find(separator);
  if (cut == std::string_view::npos) return 0;
  const std::string_view mesh = in.substr(0, cut);
  const std::string_view sidecar = in.substr(cut + separator.size());
  const bool vrml = mesh.substr(0, 5) == "#VRML";
  const std::size_t first = sidecar.find_first_not_of(" \t\r\n");
  const bool json = first != std::string_view::npos && sidecar[first] == '{';
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(in.data());
  const std::string mesh_path = fba::fuzz::write_input(bytes, mesh.size(), vrml ? ".wrl" : ".obj", "mesh");
  fba::player::FaceLoadOptions options;
  options.fdp_path = fba::fuzz::write_input(bytes + cut + separator.size(), sidecar.size(), json ? ".json" : ".fdp", "sidecar");
  options.require_fapu = false;
  fba::Face face;
  std::vector<std::string> warnings;
  if (fba::player::load_face(mesh_path, options, &face, &warnings).ok()) fba::fuzz::check_loaded_face(face);
  return 0;
}
