#include "fba/standard/status.h"

namespace fba {

const char* to_string(Errc code) {
  switch (code) {
    case Errc::kOk: return "ok";
    case Errc::kIoError: return "i/o error";
    case Errc::kSyntax: return "syntax error";
    case Errc::kOutOfRange: return "value out of range";
    case Errc::kTruncated: return "truncated input";
    case Errc::kCorrupt: return "corrupt input";
    case Errc::kUnsupported: return "unsupported feature";
    case Errc::kMissingFeaturePoint: return "missing feature point";
    case Errc::kInvalidMesh: return "invalid mesh";
    case Errc::kInvalidArgument: return "invalid argument";
  }
  return "unknown error";
}

}  // namespace fba
