// Small pieces the sub-commands share: the bundled default face, frame ranges.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fba/standard/status.h"
#include "player/cli/cli_args.h"

namespace fba::player {

// The bundled Song face: beside an installed binary (<prefix>/share/fba/faces/song.glb),
// else in samples/faces/ of the checkout the binary was built in (searched
// upwards from the executable), else "samples/faces/song.glb" (relative to the
// working directory).
std::string default_face_path();
// The bundled body: <prefix>/share/fba/bodies/makehuman.glb or samples/bodies/makehuman.glb
// in a directory above the executable (else that relative path).
std::string default_body_path();

// The preamble every sub-command shares. Parses `args` against `specs`;
// "--help" prints `usage` to stdout (exit code 0). A bad option, a number of
// positional arguments outside [min_positional, max_positional], or a missing
// option of `required` prints "error: ..." (bad option only) and `usage` to
// stderr (exit code 2). Returns true when the command goes on; otherwise
// false with *exit_code set.
bool parse_command(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs, const char* usage,
                   std::size_t min_positional, std::size_t max_positional, const std::vector<std::string>& required,
                   ParsedArgs* out, int* exit_code);

// Parses "A:B" (inclusive output frame numbers; "A:" = to the end, ":B" = from 0).
// Errors: kInvalidArgument naming the option's text.
Status parse_frame_range(const std::string& text, std::int64_t* first, std::int64_t* last);

// Parses --size "WxH" or "N" (square), 16..8192 each. Errors: kInvalidArgument.
Status parse_size(const std::string& text, int* w, int* h);

}  // namespace fba::player
