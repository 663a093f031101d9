// fbaplayer info FILE: what a stream holds (frames, rate, duration, FAPs used and their ranges).
// fbaplayer info --json FILE...: the same facts as one JSON object per file, for batch pre-checks.
#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "codec/bap_text.h"
#include "codec/fap_source.h"
#include "codec/fap_text.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_body_options.h"
#include "player/cli/cli_common.h"

namespace fba::player {
namespace {

constexpr const char* kUsage =
    "usage: fbaplayer info FILE [--bap-dialect mpeg4|vreng]\n"
    "       fbaplayer info --json FILE... [--bap-dialect mpeg4|vreng]\n"
    "  Prints version, name, frame rate, frame count, duration, the FAP groups and\n"
    "  FAPs used (or BAPs) and each one's value range. FILE: .fap, .bap or .fba.\n"
    "  For BAPs: the dialect (mpeg4, or vreng: recognised from a 3.2 header over 186-flag\n"
    "  mask lines, or given with --bap-dialect), ranges in degrees / mm in its units, and the\n"
    "  extension BAPs (187-296) the stream sets.\n"
    "  --json: one line per FILE, read through to its end:\n"
    "    {\"file\":F,\"ok\":true,\"kind\":\"fap\"|\"bap\"|\"fba\",\"frames\":N,\"last_frame\":L,\n"
    "     \"frame_rate\":R,\"duration\":S,\"fap\":B,\"bap\":B,\"fap_frames\":N,\"bap_frames\":N,\n"
    "     \"faps_used\":[..],\"baps_used\":[..],\"bap_dialect\":\"mpeg4\"|\"vreng\"|null,\n"
    "     \"bap_mask_flags\":186|296|null,\"extension_baps_set\":[..],\"warnings\":[..],\"error\":null}\n"
    "    (\"ok\":false and \"error\":\"file:line: ...\" for a rejected file; exit 1 if any is).\n"
    "    frames counts frames (planes); duration in seconds; fap/bap: some frame carries them.\n";

// info --json for one file (any kind, through FapSource). Returns false when rejected.
bool info_json(const std::string& path, std::optional<BapDialect> forced) {
  nlohmann::json j;
  j["file"] = path;
  codec::FapSource src;
  Status s = src.open(path);
  long long frames = 0, last = -1, fap_frames = 0, bap_frames = 0;
  double last_ms = 0.0;
  std::array<bool, kNumFaps> fap_used{};
  std::vector<bool> bap_used(kNumBaps, false), bap_set(kNumBaps, false);
  if (s.ok()) {
    codec::StreamFrame f;
    while (src.next(&f)) {
      ++frames;
      last = f.frame_number;
      last_ms = f.time_ms;
      if (f.has_fap) {
        ++fap_frames;
        for (int i = 0; i < kNumFaps; ++i) fap_used[i] = fap_used[i] || f.fap.mask[i];
      }
      if (f.has_bap) {
        ++bap_frames;
        for (int i = 0; i < kNumBaps; ++i) {
          bap_used[i] = bap_used[i] || f.bap.mask[i];
          bap_set[i] = bap_set[i] || f.bap.value[i] != 0;
        }
      }
    }
    s = src.status();
    const char* kinds[] = {"fap", "bap", "fba"};
    j["kind"] = kinds[static_cast<int>(src.kind())];
  }
  j["ok"] = s.ok();
  const double rate = src.frame_rate();
  j["frames"] = frames;
  j["last_frame"] = last;
  j["frame_rate"] = std::isfinite(rate) ? rate : 0.0;
  // As the text output: (last frame number + 1) / rate for text, the last plane's time + 1/rate for .fba.
  double duration = 0.0;
  if (frames > 0 && rate > 0.0)
    duration = src.kind() == codec::StreamKind::kFba ? last_ms / 1000.0 + 1.0 / rate : (last + 1) / rate;
  j["duration"] = duration;
  j["fap"] = fap_frames > 0;
  j["bap"] = bap_frames > 0;
  j["fap_frames"] = fap_frames;
  j["bap_frames"] = bap_frames;
  nlohmann::json faps = nlohmann::json::array(), baps = nlohmann::json::array();
  for (int i = 0; i < kNumFaps; ++i)
    if (fap_used[i]) faps.push_back(i + 1);
  for (int i = 0; i < kNumBaps; ++i)
    if (bap_used[i]) baps.push_back(i + 1);
  j["faps_used"] = faps;
  j["baps_used"] = baps;
  std::vector<std::string> warnings = src.warnings();
  j["bap_dialect"] = nullptr;
  j["bap_mask_flags"] = nullptr;
  if (s.ok() && src.has_bap()) {
    const codec::BapTextLayout* layout = src.bap_text_layout();
    const BapStreamUnits units = bap_stream_units(layout, forced);
    j["bap_dialect"] = to_string(units.dialect);
    j["bap_mask_flags"] = layout ? layout->mask_flags : kNumBaps;
    warnings.insert(warnings.end(), units.warnings.begin(), units.warnings.end());
  }
  nlohmann::json ext = nlohmann::json::array();
  for (int i = kNumBapsV31; i < kNumBaps; ++i)
    if (bap_set[i]) ext.push_back(i + 1);
  j["extension_baps_set"] = ext;
  j["warnings"] = warnings;
  j["error"] = s.ok() ? nlohmann::json(nullptr) : nlohmann::json(s.message);
  std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  return s.ok();
}

struct Range {
  long long min = LLONG_MAX, max = LLONG_MIN;
  long long frames = 0;
  void add(long long v) {
    min = std::min(min, v);
    max = std::max(max, v);
    ++frames;
  }
};

void print_header(const codec::ParamFileHeader& h, long long frames, long long last_frame_number,
                  const char* kind) {
  std::printf("file:        %s %s\n", kind, h.version.c_str());
  std::printf("name:        %s\n", h.name.c_str());
  std::printf("frame rate:  %s fps\n", codec::format_rate(h.frame_rate).c_str());
  std::printf("frames:      %lld (last frame number %lld)\n", frames, last_frame_number);
  std::printf("duration:    %.3f s\n", frames ? (last_frame_number + 1) / h.frame_rate : 0.0);
}

int info_fap(const std::string& path) {
  codec::FapTextReader reader;
  if (Status s = reader.open(path); !s.ok()) return report_error(s);
  std::array<Range, kNumFaps + 6> ranges;  // FAP 3..68 at n-1; viseme/expression fields after
  FapFrame frame;
  long long frames = 0, last = -1;
  while (reader.next_frame(&frame)) {
    ++frames;
    last = frame.frame_number;
    for (int n = 3; n <= kNumFaps; ++n)
      if (frame.has(n)) ranges[n - 1].add(frame.get(n));
    if (frame.has(1)) {
      ranges[0].add(frame.viseme.viseme_select1);
      ranges[kNumFaps].add(frame.viseme.viseme_select2);
      ranges[kNumFaps + 1].add(frame.viseme.viseme_blend);
    }
    if (frame.has(2)) {
      ranges[1].add(frame.expression.expression_select1);
      ranges[kNumFaps + 2].add(frame.expression.expression_intensity1);
      ranges[kNumFaps + 3].add(frame.expression.expression_select2);
      ranges[kNumFaps + 4].add(frame.expression.expression_intensity2);
    }
  }
  for (const std::string& w : reader.warnings()) report_warning(w);
  if (!reader.status().ok()) return report_error(reader.status());
  print_header(reader.header(), frames, last, "FAP");
  std::printf("groups used:");
  for (int g = 1; g <= kNumFapGroups; ++g) {
    int used = 0;
    for (int n = fap_group_begin(g); n < fap_group_end(g); ++n) used += ranges[n - 1].frames > 0;
    if (used) std::printf(" %d(%d/%d)", g, used, fap_group_size(g));
  }
  std::printf("\n");
  std::printf("%4s  %-22s %-5s %7s %9s %9s\n", "FAP", "name", "unit", "frames", "min", "max");
  if (ranges[0].frames)
    std::printf("%4d  %-22s %-5s %7lld  select1 %lld..%lld select2 %lld..%lld blend %lld..%lld\n", 1,
                fap_info(1).name, "-", ranges[0].frames, ranges[0].min, ranges[0].max, ranges[kNumFaps].min,
                ranges[kNumFaps].max, ranges[kNumFaps + 1].min, ranges[kNumFaps + 1].max);
  if (ranges[1].frames)
    std::printf("%4d  %-22s %-5s %7lld  select1 %lld..%lld intensity1 %lld..%lld select2 %lld..%lld "
                "intensity2 %lld..%lld\n",
                2, fap_info(2).name, "-", ranges[1].frames, ranges[1].min, ranges[1].max,
                ranges[kNumFaps + 2].min, ranges[kNumFaps + 2].max, ranges[kNumFaps + 3].min,
                ranges[kNumFaps + 3].max, ranges[kNumFaps + 4].min, ranges[kNumFaps + 4].max);
  for (int n = 3; n <= kNumFaps; ++n) {
    const Range& r = ranges[n - 1];
    if (!r.frames) continue;
    std::printf("%4d  %-22s %-5s %7lld %9lld %9lld\n", n, fap_info(n).name, to_string(fap_info(n).unit),
                r.frames, r.min, r.max);
  }
  return 0;
}

int info_bap(const std::string& path, std::optional<BapDialect> forced) {
  codec::BapTextReader reader;
  if (Status s = reader.open(path); !s.ok()) return report_error(s);
  const BapStreamUnits units = bap_stream_units(&reader.layout(), forced);
  std::vector<Range> ranges(kNumBaps);
  BapFrame frame;
  long long frames = 0, last = -1;
  while (reader.next_frame(&frame)) {
    ++frames;
    last = frame.frame_number;
    for (int i = 0; i < kNumBaps; ++i)
      if (frame.mask[i]) ranges[i].add(frame.value[i]);
  }
  for (const std::string& w : reader.warnings()) report_warning(w);
  if (!reader.status().ok()) return report_error(reader.status());
  for (const std::string& w : units.warnings) report_warning(w);
  print_header(reader.header(), frames, last, "BAP");
  std::printf("mask lines:  %d flags\n", reader.layout().mask_flags);
  std::printf("BAP dialect: %s, %s\n", describe_bap_units(units.dialect, units.version).c_str(),
              units.recognised ? "recognised from the file" : "given by --bap-dialect");
  int used = 0;
  for (const Range& r : ranges) used += r.frames > 0;
  std::printf("BAPs used:   %d of %d\n", used, reader.bap_count());
  std::vector<BapRange> table;
  for (const Range& r : ranges) table.push_back({r.min, r.max, r.frames});
  print_bap_ranges(table, units.units);
  return 0;
}

}  // namespace

int cli_info(const Args& args) {
  ParsedArgs a;
  if (int code = 0; !parse_command(args, with_body_options({{"json", false}}, kOptDialect), kUsage, 1, SIZE_MAX, {}, &a, &code))
    return code;
  BodyOptions opt;
  if (Status s = parse_body_options(a, &opt); !s.ok()) return report_usage_error(s);
  if (a.has("json")) {
    bool all_ok = true;
    for (const std::string& p : a.positional) all_ok = info_json(p, opt.dialect) && all_ok;
    return all_ok ? 0 : 1;
  }
  if (a.positional.size() != 1) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string& path = a.positional[0];
  codec::StreamKind kind;
  if (Status s = codec::sniff_stream_kind(path, &kind); !s.ok()) return report_error(s);
  switch (kind) {
    case codec::StreamKind::kFapText: return info_fap(path);
    case codec::StreamKind::kBapText: return info_bap(path, opt.dialect);
    case codec::StreamKind::kFba:
      if (opt.dialect) report_warning(path + ": --bap-dialect is not applied to a binary stream here (its ranges are shown in MPEG-4 units)");
      return cli_info_fba(path);
  }
  return 1;
}

}  // namespace fba::player
