// Helpers of the face-loader fuzz harnesses: a per-process scratch folder for
// the input files (the loaders read paths), and the consistency check of a
// face that loaded (abort() on a broken invariant, so libFuzzer reports it).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fba/face/face.h"
#include "player/io/face_io.h"

namespace fba::fuzz {

// The scratch folder, made once per process and reused by every input.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    // /dev/shm when there is one: the loaders read files, memory is faster than a disk.
    char tmpl[] = "/dev/shm/fba_fuzz_XXXXXX";
    char fallback[] = "/tmp/fba_fuzz_XXXXXX";
    const char* d = mkdtemp(tmpl);
    if (d == nullptr) d = mkdtemp(fallback);
    if (d == nullptr) std::abort();
    return std::string(d);
  }();
  return dir;
}

// Writes `data` to scratch_dir()/NAME (default "input" + ext) and returns the path.
inline std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& ext,
                               const std::string& name = "input") {
  const std::string path = scratch_dir() + "/" + name + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

// What load_face promises of a face it returns.
inline void check_loaded_face(const Face& face) {
  for (const Mesh& m : face.meshes) {
    for (const auto& t : m.triangles)
      for (int k = 0; k < 3; ++k)
        if (t[k] >= m.positions.size()) std::abort();
    if (!m.normals.empty() && m.normals.size() != m.positions.size()) std::abort();
    if (!m.uvs.empty() && m.uvs.size() != m.positions.size()) std::abort();
    if (m.texture >= 0 && static_cast<std::size_t>(m.texture) >= face.textures.size()) std::abort();
  }
  for (const auto& slot : face.fps) {
    if (!slot || slot->mesh < 0) continue;
    const FeaturePoint& fp = *slot;
    if (static_cast<std::size_t>(fp.mesh) >= face.meshes.size()) std::abort();
    if (fp.vertex < 0 || static_cast<std::size_t>(fp.vertex) >= face.meshes[static_cast<std::size_t>(fp.mesh)].positions.size())
      std::abort();
  }
}

}  // namespace fba::fuzz
