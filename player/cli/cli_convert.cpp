// fbaplayer convert IN OUT: rewrite a .fap (or .bap) file canonically.
#include <cstdio>

#include "codec/bap_text.h"
#include "codec/fap_source.h"
#include "codec/fap_text.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_common.h"
#include "player/cli/cli_outputs.h"

namespace fba::player {
namespace {

constexpr const char* kUsage =
    "usage: fbaplayer convert IN OUT [--skip-existing]\n"
    "  Reads a .fap (2.0/2.1/2.2) or .bap (3.1/3.2) file, quirks included, and writes\n"
    "  it canonically: FAP 2.1 (68 flags, integers, one mask and one value line per\n"
    "  frame) or BAP 3.2. OUT appears only when the whole input read without error;\n"
    "  --skip-existing does nothing when it exists.\n";

template <typename Reader, typename Writer, typename Frame>
int convert(const std::string& in, const std::string& out) {
  Reader reader;
  if (Status s = reader.open(in); !s.ok()) return report_error(s);
  Writer writer;
  if (Status s = writer.open(out, reader.header().name, reader.header().frame_rate); !s.ok())
    return report_error(s);
  Frame frame;
  while (reader.next_frame(&frame)) {
    if (Status s = writer.write(frame); !s.ok()) return report_error(s);
  }
  for (const std::string& w : reader.warnings()) report_warning(w);
  if (!reader.status().ok()) return report_error(reader.status());
  if (Status s = writer.finish(); !s.ok()) return report_error(s);
  return 0;
}

}  // namespace

int cli_convert(const Args& args) {
  ParsedArgs a;
  if (int code = 0; !parse_command(args, {skip_existing_option()}, kUsage, 2, 2, {}, &a, &code)) return code;
  if (skip_existing(a, a.positional[0], {a.positional[1]})) return 0;
  codec::StreamKind kind;
  if (Status s = codec::sniff_stream_kind(a.positional[0], &kind); !s.ok()) return report_error(s);
  if (kind == codec::StreamKind::kFapText)
    return convert<codec::FapTextReader, codec::FapTextWriter, FapFrame>(a.positional[0], a.positional[1]);
  if (kind == codec::StreamKind::kBapText)
    return convert<codec::BapTextReader, codec::BapTextWriter, BapFrame>(a.positional[0], a.positional[1]);
  return report_error(Status::error(Errc::kInvalidArgument,
                                    a.positional[0] + ": convert rewrites text files; use 'decode' for .fba"));
}

}  // namespace fba::player
