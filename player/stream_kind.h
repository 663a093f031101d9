// Which kind of stream a file holds, from its first bytes (not its extension).
#pragma once

#include <string>

#include "fba/status.h"

namespace fba::player {

enum class StreamKind { kFapText, kBapText, kFbaBinary };

// Binary FBA starts with a start-code prefix 00 00 01; text files are told
// apart by their header's version (2.x = FAP, 3.x = BAP), skipping comments.
// Errors: kIoError (cannot read), kTruncated (empty), kSyntax (neither).
Status detect_stream_kind(const std::string& path, StreamKind* kind);

}  // namespace fba::player
