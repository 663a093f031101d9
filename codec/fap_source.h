// FapSource: the player's single entry point for animation streams.
//
// Opens a text .fap (FAP file 2.x), a text .bap (BAP file 3.x) or a binary
// .fba stream, recognised by content (not by extension: a binary stream starts
// with the start code 0x000001BA or the legacy 0x00000101; text by its header
// version), and yields one frame at a time: frame number, presentation time,
// FAP and/or BAP values exactly as the stream carries them.
// A .fap can be paired with a .bap (open(fap, bap)): frames with the same frame
// number are merged, the others come alone, in frame-number order.
//
// Memory does not depend on the stream length. frame_rate() is known after
// open() (for .fba the first plane is decoded then; 30 fps if the stream never
// signals a rate). frame_count() is the header's count for text, -1 for .fba.
// Errors: the readers' Status ("file:line: ..." / "file: bit N: ..."); after
// an error next() returns false and status() tells it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "codec/fba_syntax.h"
#include "fba/standard/status.h"

namespace fba::codec {

class FapTextReader;
class BapTextReader;
struct BapTextLayout;
class FbaDecoder;

enum class StreamKind { kFapText, kBapText, kFba };

// Sniffs a file's kind from its first bytes. Errors: kIoError, kSyntax (neither).
Status sniff_stream_kind(const std::string& path, StreamKind* kind);
// The same from bytes already read (up to the first 4096 of a stream; `name`
// appears in messages). Errors: kSyntax (neither, or n == 0: empty).
Status sniff_stream_bytes(const unsigned char* head, size_t n, const std::string& name, StreamKind* kind);

class FapSource {
 public:
  FapSource();
  ~FapSource();
  FapSource(const FapSource&) = delete;
  FapSource& operator=(const FapSource&) = delete;

  // Opens `path` (any kind); `bap_path` (optional) adds a .bap text stream to
  // a .fap text stream. Errors as the readers'; kInvalidArgument for a pairing
  // that makes no sense (a .bap beside an .fba or a .bap).
  Status open(const std::string& path, const std::string& bap_path = "");

  StreamKind kind() const { return kind_; }
  double frame_rate() const { return frame_rate_; }
  std::int64_t frame_count() const { return frame_count_; }
  bool has_fap() const { return has_fap_; }  // the stream can carry FAPs
  bool has_bap() const { return has_bap_; }

  // Next frame; false at the end or on error.
  bool next(StreamFrame* out);
  const Status& status() const { return status_; }
  // Non-fatal reader warnings (text quirks), each with its location.
  std::vector<std::string> warnings() const;
  // The layout of the .bap text file read (version, mask width: what decides
  // its dialect, fba/body/bap_semantics.h), nullptr when the BAPs come from an
  // .fba stream or there are none. Valid after a successful open().
  const BapTextLayout* bap_text_layout() const;
  // The binary decoder when kind() == kFba (syntax of the last plane), else nullptr.
  const FbaDecoder* fba_decoder() const { return fba_.get(); }

 private:
  bool next_text(StreamFrame* out);

  StreamKind kind_ = StreamKind::kFapText;
  std::unique_ptr<FapTextReader> fap_text_;
  std::unique_ptr<BapTextReader> bap_text_;
  std::unique_ptr<FbaDecoder> fba_;
  Status status_;
  double frame_rate_ = 25.0;
  std::int64_t frame_count_ = -1;
  bool has_fap_ = false, has_bap_ = false;
  // Look-ahead frames (first .fba plane; pending text frames when merging).
  StreamFrame pending_;
  bool have_pending_ = false;
  FapFrame fap_next_;
  BapFrame bap_next_;
  bool fap_ready_ = false, bap_ready_ = false;
  bool fap_done_ = true, bap_done_ = true;
};

}  // namespace fba::codec
