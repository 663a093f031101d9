// fbaplayer convert IN OUT: rewrite a .fap (or .bap) file canonically.
#include <cstdio>

#include "codec/bap_text.h"
#include "codec/fap_source.h"
#include "codec/fap_text.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_body_options.h"
#include "player/cli/cli_common.h"
#include "player/cli/cli_outputs.h"

namespace fba::player {
namespace {

constexpr const char* kUsage =
    "usage: fbaplayer convert IN OUT [--bap-dialect mpeg4|vreng] [--skip-existing]\n"
    "  Reads a .fap (2.0/2.1/2.2) or .bap (3.1/3.2) file, quirks included, and writes\n"
    "  it canonically: FAP 2.1 (68 flags, integers, one mask and one value line per\n"
    "  frame) or BAP 3.2 (296 flags, MPEG-4 units). A VREng .bap (recognised: a 3.2 header\n"
    "  over 186-flag mask lines; or --bap-dialect vreng) has its values rewritten in\n"
    "  MPEG-4 units (1e-5 rad, 1 mm; rounded), with a warning. OUT appears only when the\n"
    "  whole input read without error; --skip-existing does nothing when it exists.\n";

// `to_canonical` rewrites a frame in the output's units (identity for FAP files).
template <typename Reader, typename Writer, typename Frame, typename Rewrite>
int convert(Reader& reader, const std::string& out, Rewrite to_canonical) {
  Writer writer;
  if (Status s = writer.open(out, reader.header().name, reader.header().frame_rate); !s.ok())
    return report_error(s);
  Frame frame, canonical;
  while (reader.next_frame(&frame)) {
    if (Status s = to_canonical(frame, &canonical); !s.ok()) return report_error(s);
    if (Status s = writer.write(canonical); !s.ok()) return report_error(s);
  }
  for (const std::string& w : reader.warnings()) report_warning(w);
  if (!reader.status().ok()) return report_error(reader.status());
  if (Status s = writer.finish(); !s.ok()) return report_error(s);
  return 0;
}

}  // namespace

int cli_convert(const Args& args) {
  ParsedArgs a;
  if (int code = 0; !parse_command(args, with_body_options({skip_existing_option()}, kOptDialect), kUsage, 2, 2, {}, &a, &code))
    return code;
  BodyOptions opt;
  if (Status s = parse_body_options(a, &opt); !s.ok()) return report_usage_error(s);
  if (skip_existing(a, a.positional[0], {a.positional[1]})) return 0;
  const std::string& in = a.positional[0];
  codec::StreamKind kind;
  if (Status s = codec::sniff_stream_kind(in, &kind); !s.ok()) return report_error(s);
  if (kind == codec::StreamKind::kFapText) {
    codec::FapTextReader reader;
    if (Status s = reader.open(in); !s.ok()) return report_error(s);
    return convert<codec::FapTextReader, codec::FapTextWriter, FapFrame>(reader, a.positional[1], [](const FapFrame& f, FapFrame* o) {
      *o = f;
      return Status::success();
    });
  }
  if (kind == codec::StreamKind::kBapText) {
    codec::BapTextReader reader;
    if (Status s = reader.open(in); !s.ok()) return report_error(s);
    const BapStreamUnits units = bap_stream_units(&reader.layout(), opt.dialect);
    for (const std::string& w : units.warnings) report_warning(w);
    const bool rescale = units.dialect != BapDialect::kMpeg4;
    if (rescale)
      report_warning(in + ": values rewritten from " + describe_bap_units(units.dialect, units.version) + " to " +
                     describe_bap_units(BapDialect::kMpeg4, "3.2") + ", rounded");
    return convert<codec::BapTextReader, codec::BapTextWriter, BapFrame>(reader, a.positional[1], [&](const BapFrame& f, BapFrame* o) {
      if (!rescale) {
        *o = f;
        return Status::success();
      }
      const Status s = to_mpeg4_units(f, units.units, o);
      return s.ok() ? s : Status::error(s.code, in + ": frame " + std::to_string(f.frame_number) + ": " + s.message);
    });
  }
  return report_error(Status::error(Errc::kInvalidArgument,
                                    a.positional[0] + ": convert rewrites text files; use 'decode' for .fba"));
}

}  // namespace fba::player
