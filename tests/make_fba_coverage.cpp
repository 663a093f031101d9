// make_fba_coverage DIR: writes the syntax-coverage streams and their expected
// decodes (tests/fba_coverage_streams.h) into DIR (samples/conformance).
#include <cstdio>

#include "tests/fba_coverage_streams.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_fba_coverage DIR\n");
    return 2;
  }
  const fba::Status s = fba::test::write_coverage_streams(argv[1]);
  if (!s.ok()) {
    std::fprintf(stderr, "error: %s\n", s.message.c_str());
    return 1;
  }
  for (const auto& c : fba::test::coverage_streams()) std::printf("| `%s.fba` | %s |\n", c.name, c.what);
  return 0;
}
