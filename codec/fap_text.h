// The ASCII .fap format (FAP file versions 2.0, 2.1, 2.2): streaming reader
// and canonical writer.
//
// Based on: shared/spec/mpeg4-fba.md §4.1 (Xface FapFile.cpp, Greta
// FAPFileWriter.java, the visage/MPEG-4 reference encoder).
//
// Layout: header "<version> <name> <frame_rate> <number_of_frames>", then per
// frame a mask line (68 flags, FAP 1..68) and a value line "<frame_number>
// <values of the masked FAPs in FAP order>"; FAP 1 takes 4 values (viseme),
// FAP 2 takes 6 (expression), FAPs 3..68 one integer each (FAPU counts).
//
// Real-file quirks the reader accepts: '#' comments anywhere, blank lines,
// names with spaces, CRLF, no final newline, floats where integers belong
// (rounded half away from zero, warned once), 69 mask flags (Greta; the 69th
// is ignored, warned once), frame numbers that skip, a negative frame rate
// (warned, magnitude used), unknown 2.x versions (warned).
// Errors (Status, "file:line: reason"): header with too few fields, version
// not 2.x, non-numbers, a flag other than 0/1, too few/many values for the
// mask, viseme/expression fields outside their ranges (spec §1.4-1.5; a FAP
// 3..68 value beyond the intra-codable ±1860·QP only warns: P frames
// accumulate past it in real streams), frame numbers that go
// back, more or fewer frames than the header declares, a mask line without
// its value line, empty input, lines over 1 MiB (binary garbage).
// Memory use is independent of the file's length.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "codec/param_text.h"
#include "codec/text_reader.h"
#include "fba/standard/fap_frame.h"
#include "fba/standard/status.h"

namespace fba::codec {

using FapFileHeader = ParamFileHeader;

// Largest |value| a FAP 3..68 can have in any stream: 31·60 quantized steps of QP (spec §5.5).
std::int32_t fap_value_limit(int fap);

class FapTextReader {
 public:
  // Opens the file and reads its header. "-" reads standard input.
  Status open(const std::string& path);
  // Reads from memory that outlives the reader.
  Status open_memory(std::string_view data, const std::string& name);

  const FapFileHeader& header() const { return header_; }

  // Reads the next frame. Returns false at the end of the stream or on an
  // error; status() is then ok (clean end) or the error.
  bool next_frame(FapFrame* frame);

  const Status& status() const { return status_; }
  // Warnings so far, each kind once, with "file:line:" of its first occurrence.
  const std::vector<std::string>& warnings() const { return warnings_.messages; }
  std::int64_t frames_read() const { return frames_read_; }

 private:
  Status read_header();
  Status parse_values(FapFrame* frame, int set_count);

  LineReader in_;
  FapFileHeader header_;
  Status status_;
  Warnings warnings_;
  std::int64_t frames_read_ = 0;
  std::int64_t last_frame_number_ = 0;
  bool done_ = false;
};

// Writes canonical .fap 2.1: one mask line (68 flags) and one value line per
// frame, integers only. The header's frame count is the number of frames
// written; the file appears atomically at finish().
class FapTextWriter {
 public:
  // `comment` (optional) becomes a first line "# comment".
  Status open(const std::string& path, const std::string& name, double frame_rate,
              const std::string& comment = "");
  // Errors: kInvalidArgument for a frame number that goes back.
  Status write(const FapFrame& frame);
  Status finish();
  std::int64_t frames_written() const { return frames_; }

 private:
  ParamTextSink sink_;
  std::string name_;
  std::string comment_;
  double frame_rate_ = 25.0;
  std::int64_t frames_ = 0;
  std::string line_;  // reused line buffer
};

}  // namespace fba::codec
