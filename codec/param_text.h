// Shared pieces of the .fap and .bap text formats: the header line, the mask
// line and the canonical writer's file assembly.
//
// Based on: shared/spec/mpeg4-fba.md §4.1. Header = "<version> <name> <frame_rate>
// <number_of_frames>", where the name may contain spaces (Greta): the first
// token is the version, the last two the rate and count, the rest the name.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codec/atomic_file.h"
#include "codec/text_reader.h"
#include "fba/standard/status.h"

namespace fba::codec {

struct ParamFileHeader {
  std::string version;       // as written, e.g. "2.1"
  std::string name;          // may contain spaces; may be empty only when written by us
  double frame_rate = 25.0;  // frames per second, > 0 (a negative rate is read as its magnitude)
  std::int64_t frame_count = 0;
};

// Collects warnings, each kind once (with the location of its first occurrence).
struct Warnings {
  std::vector<std::string> messages;
  unsigned reported = 0;  // bit set of kinds already reported
  void once(unsigned kind_bit, const std::string& message) {
    if (reported & kind_bit) return;
    reported |= kind_bit;
    messages.push_back(message);
  }
};

enum WarningKind : unsigned {
  kWarnFloatValue = 1u << 0,
  kWarnNegativeRate = 1u << 1,
  kWarnExtraMaskFlag = 1u << 2,
  kWarnVersion = 1u << 3,
  kWarnFloatFrameNumber = 1u << 4,
  kWarnRepeatedFrame = 1u << 5,
  kWarnValueRange = 1u << 6,
};

// Parses the header from the reader's current tokens. `versions` lists the
// accepted version strings (others with the same major number: warning;
// otherwise an error naming the kind of file). Errors carry file:line.
Status parse_header(LineReader& in, const std::vector<std::string>& versions, const char* kind,
                    ParamFileHeader* out, Warnings* warnings);

// Parses a mask line of `count` flags (0/1); `extra_allowed` trailing flags are
// accepted with a warning (Greta writes 69 FAP flags). Returns the number of set flags.
Status parse_mask(LineReader& in, int count, int extra_allowed, bool* mask, int* set_count,
                  Warnings* warnings);

// Parses the frame number (first token). Floats are rounded with a warning.
Status parse_frame_number(LineReader& in, std::int64_t previous, bool first, std::int64_t* out,
                          Warnings* warnings);

// The first half of begin_frame: advances to the next frame's mask line and
// checks it against the header's frame count. Returns false at the clean end
// of input (*status ok) or on an error (*status set); true with the reader on
// the mask line (not parsed yet: a reader whose mask width depends on the
// line itself, such as .bap 3.2, looks at its token count first).
bool next_mask_line(LineReader& in, const ParamFileHeader& header, std::int64_t frames_read, Status* status);
// The second half: advances from a parsed mask line to its value line.
// Errors: kTruncated "mask line without its value line".
bool next_value_line(LineReader& in, Status* status);

// Starts reading the next frame: reads its mask line (`count` flags plus
// `extra_allowed`), checks it against the header's frame count, and advances
// to its value line. Returns false at the clean end of input (*status ok) or on
// an error (*status set); true with the reader on the value line.
bool begin_frame(LineReader& in, const ParamFileHeader& header, std::int64_t frames_read, int count,
                 int extra_allowed, bool* mask, int* set_count, Warnings* warnings, Status* status);

// Formats a frame rate as the shortest text that reads back exactly ("25", "29.97").
std::string format_rate(double rate);

// Canonical writer core: the body goes to a temporary file while frames
// stream in; finish() writes "<comment>\n<header>\n" + body atomically, with
// the frame count known only then. Bounded memory for any length.
class ParamTextSink {
 public:
  ParamTextSink() = default;
  ~ParamTextSink();
  ParamTextSink(const ParamTextSink&) = delete;
  ParamTextSink& operator=(const ParamTextSink&) = delete;

  // Prepares the body store (an anonymous temporary file). Errors: kIoError.
  Status open(const std::string& path);
  void append(const char* data, size_t size);
  // Checks that frame numbers do not go back, then writes the mask line
  // ("0 1 ...", `count` flags) and the frame number into *line (cleared first).
  // Errors: kInvalidArgument.
  Status begin_frame(std::int64_t frame_number, const bool* mask, int count, std::string* line);
  // Writes "<# comment>\n<header_line>\n<body>" to the path atomically.
  Status finish(const std::string& comment, const std::string& header_line);

 private:
  std::string path_;
  std::FILE* body_ = nullptr;  // std::tmpfile(): removed by the system when closed
  bool failed_ = false;
  std::int64_t last_frame_number_ = -1;
};

}  // namespace fba::codec
