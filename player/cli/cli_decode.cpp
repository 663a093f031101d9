// fbaplayer decode IN.fba -o OUT.fap [--bap OUT.bap]: binary FBA -> canonical text.
#include <cstdio>
#include <filesystem>

#include "codec/bap_text.h"
#include "codec/fap_source.h"
#include "codec/fap_text.h"
#include "codec/fba_decoder.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_common.h"
#include "player/cli/cli_outputs.h"

namespace fba::player {
namespace {

constexpr const char* kUsage =
    "usage: fbaplayer decode IN.fba -o OUT.fap [--bap OUT.bap] [--skip-existing]\n"
    "  Decodes a binary MPEG-4 FBA stream to canonical text: the face part (FAPs) to\n"
    "  OUT.fap (FAP file 2.1), the body part (BAPs) to OUT.bap (BAP file 3.2).\n"
    "  A body-only stream may name its .bap with -o. Values are exactly what the\n"
    "  bitstream reconstructs (no left/right interpolation); frame numbers count\n"
    "  skipped frames. Outputs appear only when the whole stream decoded, OUT (-o)\n"
    "  last: --skip-existing does nothing when OUT exists.\n";

}  // namespace

int cli_decode(const Args& args) {
  ParsedArgs a;
  if (int code = 0; !parse_command(args, {{"output", true, "o"}, {"bap", true}, skip_existing_option()}, kUsage, 1, 1,
                                   {"output"}, &a, &code))
    return code;
  const std::string in = a.positional[0];
  if (skip_existing(a, in, {*a.get("output")})) return 0;
  codec::StreamKind kind;
  if (Status s = codec::sniff_stream_kind(in, &kind); !s.ok()) return report_error(s);
  if (kind != codec::StreamKind::kFba)
    return report_error(Status::error(Errc::kInvalidArgument, in + ": not a binary .fba stream (use 'convert' for text)"));
  codec::FapSource src;
  if (Status s = src.open(in); !s.ok()) return report_error(s);

  std::string fap_out = *a.get("output");
  std::string bap_out = a.get_or("bap", "");
  // A body-only stream: -o may name the .bap.
  const bool out_is_bap = std::filesystem::path(fap_out).extension() == ".bap";
  if (!src.has_fap() && src.has_bap() && bap_out.empty() && out_is_bap) {
    bap_out = fap_out;
    fap_out.clear();
  }
  const std::string name = std::filesystem::path(in).stem().string();
  const std::string comment = "decoded from " + std::filesystem::path(in).filename().string() + " by fbaplayer";
  codec::FapTextWriter fw;
  codec::BapTextWriter bw;
  bool fw_open = false, bw_open = false;
  bool warned_body = false;
  codec::StreamFrame f;
  while (src.next(&f)) {
    if (f.has_fap && !fap_out.empty()) {
      if (!fw_open) {
        if (Status s = fw.open(fap_out, name, src.frame_rate(), comment); !s.ok()) return report_error(s);
        fw_open = true;
      }
      if (Status s = fw.write(f.fap); !s.ok()) return report_error(s);
    }
    if (f.has_bap) {
      if (bap_out.empty()) {
        if (!warned_body) report_warning(in + ": the stream has a body part (BAPs); write it with --bap OUT.bap");
        warned_body = true;
      } else {
        if (!bw_open) {
          if (Status s = bw.open(bap_out, name, src.frame_rate(), comment); !s.ok()) return report_error(s);
          bw_open = true;
        }
        if (Status s = bw.write(f.bap); !s.ok()) return report_error(s);
      }
    }
  }
  if (!src.status().ok()) return report_error(src.status());
  if (!fw_open && !fap_out.empty()) {
    if (!src.has_fap() && src.has_bap())
      report_warning(in + ": the stream has no face part; " + fap_out + " holds no frame");
    if (Status s = fw.open(fap_out, name, src.frame_rate(), comment); !s.ok()) return report_error(s);
    fw_open = true;
  }
  // The -o output last: once it exists, the whole decode is there (--skip-existing).
  if (bw_open && !fap_out.empty())
    if (Status s = bw.finish(); !s.ok()) return report_error(s);
  if (fw_open)
    if (Status s = fw.finish(); !s.ok()) return report_error(s);
  if (bw_open && fap_out.empty())
    if (Status s = bw.finish(); !s.ok()) return report_error(s);
  return 0;
}

}  // namespace fba::player
