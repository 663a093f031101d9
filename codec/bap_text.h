// The ASCII .bap format (BAP file 3.1 with 186 BAPs, 3.2 with 296): streaming
// reader and canonical 3.2 writer.
//
// Mask widths: a "3.1" file has 186 flags per mask line. A "3.2" file has 296
// (the project's reference decodes, visage's encoder) or 186: VREng writes
// "3.2" headers over 186-flag lines (its parser knows only 186 BAPs); every
// mask line of a file has the width of its first one. Any other width is an
// error at its line. The reader only reports what it read (layout():
// version, width); what the values mean in each case (units, VREng's
// dialect) is decided where they become angles, fba/body/bap_semantics.h.
//
// Based on: shared/spec/mpeg4-fba.md §4.1 ("BAP files are version 3.1 (186
// BAPs) or 3.2 (296 BAPs incl. extension BAPs)"), same layout as .fap: header,
// then per frame a mask line (186 or 296 flags) and a value line "<frame_number>
// <one integer per masked BAP>". Same quirks and errors as codec/fap_text.h.
// shared/spec/mpeg4-bap.md §3.3, §4.1, §6 (VREng's "3.2" files: 186 flags).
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

// What a .bap file's own lines say about its layout (known after open()).
struct BapTextLayout {
  std::string file;          // the name used in messages
  std::string version;       // header version as written ("3.1", "3.2", ...)
  int mask_flags = 0;        // flags per mask line: 186 or 296; 0 for a file without frames
  long first_mask_line = 0;  // line number of the first mask line (0 without frames)
};

class BapTextReader {
 public:
  Status open(const std::string& path);
  Status open_memory(std::string_view data, const std::string& name);

  const BapFileHeader& header() const { return header_; }
  // BAPs a mask line carries: 186 for version 3.1 files and VREng's 3.2
  // files, 296 for 3.2 (layout().mask_flags once known; before the first frame
  // and for a file without frames, what the version implies).
  int bap_count() const { return bap_count_; }
  const BapTextLayout& layout() const { return layout_; }

  // Next frame (BAPs beyond bap_count() are unmasked). false at end or error.
  bool next_frame(BapFrame* frame);

  const Status& status() const { return status_; }
  const std::vector<std::string>& warnings() const { return warnings_.messages; }
  std::int64_t frames_read() const { return frames_read_ - (have_first_ ? 1 : 0); }  // handed out by next_frame

 private:
  Status read_header();
  bool read_frame(BapFrame* frame);

  LineReader in_;
  BapFileHeader header_;
  int bap_count_ = kNumBaps;
  BapTextLayout layout_;
  BapFrame first_;  // read ahead by open(), so that layout() is known before next_frame()
  bool have_first_ = false;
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
