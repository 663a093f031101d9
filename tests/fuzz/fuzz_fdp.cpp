// libFuzzer harness for the FDP readers: the sidecar JSON (player/io/fdp_json.h)
// and Xface .fdp XML (player/io/xface_fdp.h). Both get every input; a parsed
// sidecar is also applied to a small face (bindings, roles, index checks).
// Seeds: scripts/faces/*.json, ../shared/data/faces/song/song.fdp, ../shared/data/fdp/alice.fdp.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "player/io/fdp_json.h"
#include "player/io/xface_fdp.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fba::Face face;
  fba::Mesh skin;
  skin.name = "skin";
  skin.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  skin.triangles = {{0, 1, 2}};
  face.meshes.push_back(skin);
  std::vector<std::string> warnings;
  fba::player::FdpSidecar s;
  if (fba::player::parse_fdp_json(text, "fuzz.json", &s).ok()) {
    fba::Face f = face;
    (void)fba::player::apply_fdp(s, "fuzz.json", &f, &warnings);
    fba::player::FdpSidecar again;
    (void)fba::player::parse_fdp_json(fba::player::write_fdp_json(s), "rewritten.json", &again);
  }
  fba::player::FdpSidecar x;
  if (fba::player::parse_xface_fdp(text, "fuzz.fdp", &x).ok()) {
    fba::Face f = face;
    (void)fba::player::apply_fdp(x, "fuzz.fdp", &f, &warnings);
  }
  return 0;
}
