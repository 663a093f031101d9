// LineReader: streaming line and token access for the .fap/.bap text formats.
//
// Reads a file (or memory) in fixed chunks: memory use is bounded by the
// longest line (at most kMaxLineBytes), never by the file's length. Handles
// LF and CRLF, a missing final newline, blank lines and '#' comments (a '#'
// starts a comment that runs to the end of its line, anywhere in the file).
// Errors carry "name:line: what".
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fba/standard/status.h"

namespace fba::codec {

class LineReader {
 public:
  static constexpr size_t kMaxLineBytes = 1 << 20;  // a longer line is an error
  static constexpr int kMaxTokens = 512;            // more fields on a line is an error

  LineReader() = default;
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // Opens a file; "-" reads standard input. Errors: kIoError.
  Status open_file(const std::string& path);
  // Reads from memory that outlives the reader; `name` is used in messages.
  void open_memory(std::string_view data, std::string name);

  // Advances to the next line holding any non-comment, non-blank text and
  // splits it into whitespace-separated tokens. Returns false at the end of
  // input or on error (status() tells which).
  bool next_tokens();

  // The current line's tokens (valid until the next call).
  int token_count() const { return token_count_; }
  std::string_view token(int i) const { return tokens_[i]; }
  // The current line without its comment and surrounding blanks.
  std::string_view line() const { return line_; }

  long line_number() const { return line_number_; }
  const std::string& name() const { return name_; }
  const Status& status() const { return status_; }

  // "name:line: what" for the current line.
  std::string where(const std::string& what) const;
  // Sets and returns a sticky error at the current line.
  Status fail(Errc code, const std::string& what);

 private:
  bool fill();  // read more input after the unread part; false at EOF/error

  std::FILE* file_ = nullptr;
  bool owns_file_ = false;
  std::unique_ptr<char[]> buffer_;
  size_t capacity_ = 0;
  const char* data_ = nullptr;  // start of unread input
  const char* end_ = nullptr;   // end of valid input
  bool eof_ = true;
  std::string name_;
  long line_number_ = 0;
  std::string_view line_;
  std::array<std::string_view, kMaxTokens> tokens_{};
  int token_count_ = 0;
  Status status_;
};

// Number parsing for text fields. parse_integer accepts an optional sign and
// digits; when `allow_float` it also accepts a decimal/exponent number, rounds
// it half away from zero and sets *was_float. Returns false when the token is
// not a number or does not fit in 32 bits.
bool parse_integer(std::string_view token, bool allow_float, std::int32_t* out, bool* was_float);
bool parse_real(std::string_view token, double* out);

}  // namespace fba::codec
