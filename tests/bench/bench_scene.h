// The Song sample face and its rig, loaded and built once per benchmark program
// through the tests' one sample-face loader (tests/support/eval_faces.h). A
// benchmark checks `ok` and skips with `error` when the face does not load.
// shared_dir(): ../shared for the benchmarks' streams (FBA_SHARED overrides the
// configured path, as for the tests).
#pragma once

#include <cstdlib>
#include <memory>
#include <string>

#include "fba/face/face.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "tests/support/eval_faces.h"

namespace fba::bench {

inline std::string shared_dir() {
  const char* env = std::getenv("FBA_SHARED");
  return env ? env : FBA_SHARED_DIR;
}

struct Scene {
  Face face;
  Rig rig;
  bool ok = false;
  std::string error;
};

inline const Scene& scene() {
  static const std::unique_ptr<Scene> s = [] {
    auto sc = std::make_unique<Scene>();
    Status st = eval::load_sample_face(FBA_SOURCE_DIR, "song", &sc->face);
    if (st) st = build_rig(sc->face, RigOptions{}, &sc->rig);
    sc->ok = st.ok();
    sc->error = st.message;
    return sc;
  }();
  return *s;
}

}  // namespace fba::bench
