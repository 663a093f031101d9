// Reading a whole file into memory, for the text readers of player/io.
#pragma once

#include <string>

#include "fba/standard/status.h"

namespace fba::player {

// Reads the file at `path` (bytes as they are, no newline translation) into
// `out`. Errors: kIoError "PATH: cannot open" when it cannot be opened,
// "PATH: read error" when reading fails part way; `out` is then unspecified.
Status read_text_file(const std::string& path, std::string* out);

}  // namespace fba::player
