// The ASCII .bap format (BAP file 3.1 with 186 BAPs, 3.2 with 296): streaming
// reader and canonical 3.2 writer.
//
// Based on: shared/spec/mpeg4-fba.md §4.1 ("BAP files are version 3.1 (186
// BAPs) or 3.2 (296 BAPs incl. extension BAPs)"), same layout as .fap: header,
// then per frame a mask line (186 or 296 flags) and a value line "<frame_number>
// <one integer per masked BAP>". Same quirks and errors as codec/fap_text.h.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "codec/param_text.h"
#include "codec/text_reader.h"
#include "fba/standard/fap_frame.h"
#include "fba/standard/status.h"

namespace fba::codec {

using BapFileHeader = ParamFileHeader;

class BapTextReader {
 public:
  Status open(const std::string& path);
  Status open_memory(std::string_view data, const std::string& name);

  const BapFileHeader& header() const { return header_; }
  // 186 for version 3.1 files, 296 for 3.2.
  int bap_count() const { return bap_count_; }

  // Next frame (BAPs beyond bap_count() are unmasked). false at end or error.
  bool next_frame(BapFrame* frame);

  const Status& status() const { return status_; }
  const std::vector<std::string>& warnings() const { return warnings_.messages; }
  std::int64_t frames_read() const { return frames_read_; }

 private:
  Status read_header();

  LineReader in_;
  BapFileHeader header_;
  int bap_count_ = kNumBaps;
  Status status_;
  Warnings warnings_;
  std::int64_t frames_read_ = 0;
  std::int64_t last_frame_number_ = 0;
  bool done_ = false;
};

// Writes canonical .bap 3.2 (296 flags per mask line).
class BapTextWriter {
 public:
  Status open(const std::string& path, const std::string& name, double frame_rate,
              const std::string& comment = "");
  Status write(const BapFrame& frame);
  Status finish();
  std::int64_t frames_written() const { return frames_; }

 private:
  ParamTextSink sink_;
  std::string name_;
  std::string comment_;
  double frame_rate_ = 25.0;
  std::int64_t frames_ = 0;
  std::string line_;
};

}  // namespace fba::codec
