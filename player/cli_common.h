// Small pieces the sub-commands share: the bundled default face, frame ranges.
#pragma once

#include <cstdint>
#include <string>

#include "fba/status.h"

namespace fba::player {

// The bundled Song face: beside an installed binary (<prefix>/share/fba/faces/song.glb),
// else in samples/faces/ of the checkout the binary was built in (searched
// upwards from the executable), else "samples/faces/song.glb" (relative to the
// working directory).
std::string default_face_path();

// Parses "A:B" (inclusive output frame numbers; "A:" = to the end, ":B" = from 0).
// Errors: kInvalidArgument naming the option's text.
Status parse_frame_range(const std::string& text, std::int64_t* first, std::int64_t* last);

}  // namespace fba::player
