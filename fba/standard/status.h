// Status: the closed set of error codes every fba library function returns.
//
// Library code never prints and never throws across its API: a function that
// can fail returns a Status (or fills one). The message is complete and ready
// to print after "error: ", including the location: "file:line: what" for text
// input, "file: bit N: what" (or "byte N") for binary input.
#pragma once

#include <string>

namespace fba {

enum class Errc : unsigned char {
  kOk = 0,
  kIoError,              // file missing, unreadable, unwritable
  kSyntax,               // malformed text or bitstream syntax
  kOutOfRange,           // a value outside its legal range
  kTruncated,            // input ended before the syntax did
  kCorrupt,              // marker/stuffing errors, impossible states
  kUnsupported,          // valid input that this implementation does not handle (e.g. DCT coding)
  kMissingFeaturePoint,  // a face lacks an FP that is required
  kInvalidMesh,          // degenerate, non-finite or inconsistent mesh data
  kInvalidArgument,      // bad option or call argument
};

// Stable lower-case name of a code, e.g. "syntax error".
const char* to_string(Errc code);

struct [[nodiscard]] Status {
  Errc code = Errc::kOk;
  std::string message;

  bool ok() const { return code == Errc::kOk; }
  explicit operator bool() const { return ok(); }

  static Status success() { return {}; }
  static Status error(Errc c, std::string msg) { return Status{c, std::move(msg)}; }
};

}  // namespace fba
