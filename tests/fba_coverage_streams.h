// The syntax-coverage streams of samples/conformance/: small FBA streams made
// by our encoder (codec::FbaPlaneWriter with explicit plane syntax) from
// frames this file defines, with their expected decodes (the source frames:
// every value lies on its quantiser grid, so a correct decoder returns it
// exactly). Each stream exercises one feature of the syntax; see kCoverage.
#pragma once

#include <string>
#include <vector>

#include "fba/standard/status.h"

namespace fba::test {

struct CoverageStream {
  const char* name;   // file stem
  const char* what;   // what it covers (README table)
};

// All streams, in README order.
const std::vector<CoverageStream>& coverage_streams();

// Writes DIR/NAME.fba and DIR/expected/NAME.fap / NAME.bap for every stream.
Status write_coverage_streams(const std::string& dir);

}  // namespace fba::test
