// fbaplayer encode IN.fap [--bap IN.bap] -o OUT.fba [--quant Q] [--bap-quant Q]
//                  [--intra-every N] [--like ORIGINAL.fba]: text -> binary FBA.
#include <cstdio>

#include "codec/atomic_file.h"
#include "codec/fap_source.h"
#include "codec/fba_encoder.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_body_options.h"
#include "player/cli/cli_common.h"
#include "player/cli/cli_outputs.h"

namespace fba::player {
namespace {

constexpr const char* kUsage =
    "usage: fbaplayer encode IN.fap [--bap IN.bap] -o OUT.fba [--quant Q] [--bap-quant Q]\n"
    "                        [--intra-every N] [--like ORIGINAL.fba] [--skip-existing]\n"
    "  Encodes FAP (and BAP) text frames as a binary MPEG-4 FBA stream (predictive,\n"
    "  arithmetic-coded). IN may also be a .bap alone (body-only stream).\n"
    "  --bap-dialect D  unit of the .bap values: mpeg4, or vreng (rewritten in MPEG-4 units,\n"
    "                   rounded); default: recognised from the file (3.2 over 186 flags: vreng)\n"
    "  --quant Q        fap_quant 0..31 (default 1; 0 = lossless)\n"
    "  --bap-quant Q    bap_quant 0..31 (default 1; 0 = lossless)\n"
    "  --intra-every N  an intra frame at least every N frames (default 0: only the\n"
    "                   first, and where masks change or a difference needs one)\n"
    "  --like ORIG.fba  take every plane's syntax (intra pattern, quantisers, masks,\n"
    "                   ranges, flags, start codes) from ORIG: decode + encode --like\n"
    "                   gives ORIG back byte for byte\n"
    "  I/P ranges are computed from the data and sent as new min/max. Frame numbers\n"
    "  that skip become skip_frames. OUT appears only when the whole input encoded;\n"
    "  --skip-existing does nothing when it exists.\n";

}  // namespace

int cli_encode(const Args& args) {
  ParsedArgs a;
  const std::vector<OptionSpec> specs = {{"output", true, "o"}, {"quant", true},
                                         {"bap-quant", true},   {"intra-every", true}, {"like", true},
                                         skip_existing_option()};
  if (int code = 0; !parse_command(args, with_body_options(specs, kOptBap | kOptDialect), kUsage, 1, 1, {"output"}, &a, &code))
    return code;
  BodyOptions body_opt;
  if (Status s = parse_body_options(a, &body_opt); !s.ok()) return report_usage_error(s);
  const std::string in = a.positional[0];
  const std::string bap_in = body_opt.bap;
  codec::FbaEncoderOptions opt;
  long long v = 0;
  if (a.has("quant")) {
    if (Status s = parse_int_option(a, "quant", 0, 31, &v); !s.ok()) return report_usage_error(s);
    opt.fap_quant = static_cast<int>(v);
  }
  if (a.has("bap-quant")) {
    if (Status s = parse_int_option(a, "bap-quant", 0, 31, &v); !s.ok()) return report_usage_error(s);
    opt.bap_quant = static_cast<int>(v);
  }
  if (a.has("intra-every")) {
    if (Status s = parse_int_option(a, "intra-every", 0, 1LL << 40, &v); !s.ok()) return report_usage_error(s);
    opt.intra_every = v;
  }
  const std::string like = a.get_or("like", "");
  if (skip_existing(a, in, {*a.get("output")})) return 0;
  if (!like.empty() && (a.has("quant") || a.has("bap-quant") || a.has("intra-every")))
    return report_usage_error(Status::error(Errc::kInvalidArgument,
                                      "--like takes quantisers and the intra pattern from the original; "
                                      "do not combine it with --quant/--bap-quant/--intra-every"));

  // Open once to learn the rate, the BAP dialect and report warnings; the encoder replays twice.
  BapStreamUnits units;
  {
    codec::FapSource probe;
    if (Status s = probe.open(in, bap_in); !s.ok()) return report_error(s);
    if (probe.kind() == codec::StreamKind::kFba)
      return report_error(Status::error(Errc::kInvalidArgument, in + ": already a binary stream (input must be .fap/.bap text)"));
    opt.frame_rate = probe.frame_rate();
    if (probe.has_bap()) units = bap_stream_units(probe.bap_text_layout(), body_opt.dialect);
  }
  // The bitstream carries MPEG-4 units only: VREng values are rewritten (spec §3.3).
  for (const std::string& w : units.warnings) report_warning(w);
  const bool rescale = units.dialect != BapDialect::kMpeg4;
  if (rescale)
    report_warning((bap_in.empty() ? in : bap_in) + ": BAP values rewritten from " + describe_bap_units(units.dialect, units.version) +
                   " to " + describe_bap_units(BapDialect::kMpeg4, "3.2") + ", rounded");
  bool warned = false;
  codec::FrameReplay replay = [&](const codec::FrameVisitor& visit) -> Status {
    codec::FapSource src;
    if (Status s = src.open(in, bap_in); !s.ok()) return s;
    codec::StreamFrame f;
    while (src.next(&f)) {
      if (rescale && f.has_bap) {
        BapFrame b;
        if (Status s = to_mpeg4_units(f.bap, units.units, &b); !s.ok())
          return Status::error(s.code, "frame " + std::to_string(f.frame_number) + ": " + s.message);
        f.bap = b;
      }
      if (Status s = visit(f); !s.ok()) return s;
    }
    if (!warned) {
      for (const std::string& w : src.warnings()) report_warning(w);
      warned = true;
    }
    return src.status();
  };

  codec::AtomicFile out;
  if (Status s = out.open(*a.get("output")); !s.ok()) return report_error(s);
  codec::ByteSink sink = [&](const std::uint8_t* p, size_t n) { out.write(p, n); };
  codec::FbaEncodeStats stats;
  Status s = like.empty() ? codec::encode_fba(replay, opt, sink, &stats)
                          : codec::encode_fba_like(replay, like, sink, &stats);
  if (!s.ok()) {
    out.abandon();
    return report_error(s);
  }
  if (Status c = out.commit(); !c.ok()) return report_error(c);
  std::fprintf(stderr, "%s: %lld frames (%lld intra), %lld bytes\n", a.get("output")->c_str(),
               static_cast<long long>(stats.planes), static_cast<long long>(stats.intra_planes),
               static_cast<long long>(stats.bytes));
  return 0;
}

}  // namespace fba::player
