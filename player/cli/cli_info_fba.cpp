// fbaplayer info X.fba: what a binary FBA stream holds, from its syntax.
#include <algorithm>
#include <climits>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "codec/fba_decoder.h"
#include "fba/body/bap_semantics.h"
#include "player/cli/cli.h"

namespace fba::player {
namespace {

struct Range {
  long long min = LLONG_MAX, max = LLONG_MIN, frames = 0;
  void add(long long v) {
    min = std::min(min, v);
    max = std::max(max, v);
    ++frames;
  }
};

std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08X", v);
  return b;
}

std::string join(const std::set<int>& s) {
  std::string out;
  for (int v : s) out += (out.empty() ? "" : ",") + std::to_string(v);
  return out.empty() ? "-" : out;
}

}  // namespace

int cli_info_fba(const std::string& path) {
  codec::FbaDecoder d;
  if (Status s = d.open_file(path); !s.ok()) return report_error(s);
  codec::StreamFrame f;
  long long planes = 0, intra = 0, face_planes = 0, body_planes = 0, skipped = 0, time_codes = 0,
            plane_codes = 0, last = -1;
  double last_ms = 0;
  std::set<int> fap_quants, bap_quants, rates_x16;
  std::set<std::string> flags;
  codec::FapIntraSyntax first_fap;
  codec::BapIntraSyntax first_bap;
  bool have_fap = false, have_bap = false;
  std::vector<Range> fap_ranges(kNumFaps), bap_ranges(kNumBaps);
  while (d.next_frame(&f)) {
    const codec::FbaPlaneSyntax& p = d.plane();
    ++planes;
    last = f.frame_number;
    last_ms = f.time_ms;
    skipped += p.header.number_of_frames_to_skip;
    if (p.header.plane_start_code) ++plane_codes;
    if (p.header.is_intra) {
      ++intra;
      if (p.header.is_time_code) ++time_codes;
      if (f.has_fap) {
        fap_quants.insert(p.fap.fap_quant);
        const auto& m = p.fap.minmax;
        flags.insert(std::string("face ") + (m.is_i_new_max ? "I" : "-") + (m.is_i_new_min ? "i" : "-") +
                     (m.is_p_new_max ? "P" : "-") + (m.is_p_new_min ? "p" : "-"));
        if (!have_fap) first_fap = p.fap;
        have_fap = true;
      }
      if (f.has_bap) {
        bap_quants.insert(p.bap.bap_quant);
        const auto& m = p.bap.minmax;
        flags.insert(std::string("body ") + (m.is_i_new_max ? "I" : "-") + (m.is_i_new_min ? "i" : "-") +
                     (m.is_p_new_max ? "P" : "-") + (m.is_p_new_min ? "p" : "-"));
        if (!have_bap) first_bap = p.bap;
        have_bap = true;
      }
    }
    if (f.has_fap) {
      ++face_planes;
      for (int i = 2; i < kNumFaps; ++i)
        if (f.fap.mask[i]) fap_ranges[i].add(f.fap.value[i]);
      if (f.fap.mask[0]) fap_ranges[0].add(f.fap.viseme.viseme_select1);
      if (f.fap.mask[1]) fap_ranges[1].add(f.fap.expression.expression_select1);
    }
    if (f.has_bap) {
      ++body_planes;
      for (int i = 0; i < kNumBaps; ++i)
        if (f.bap.mask[i]) bap_ranges[i].add(f.bap.value[i]);
    }
  }
  if (!d.status().ok()) return report_error(d.status());
  const double rate = d.frame_rate();
  std::printf("file:        binary FBA stream (object start code %s)\n", hex(d.object_start_code()).c_str());
  std::printf("coding:      predictive (arithmetic), coding_type 0\n");
  std::printf("frame rate:  %g fps%s\n", rate, d.rate_signalled() ? "" : " (not signalled: default)");
  std::printf("frames:      %lld planes (last frame number %lld, %lld skipped)\n", planes, last, skipped);
  std::printf("duration:    %.3f s\n", planes ? last_ms / 1000.0 + 1.0 / rate : 0.0);
  std::printf("intra:       %lld planes; %lld with a time code; %lld plane start codes\n", intra, time_codes,
              plane_codes);
  std::printf("parts:       face (FAP) in %lld planes, body (BAP) in %lld planes\n", face_planes, body_planes);
  std::printf("quantisers:  fap_quant %s, bap_quant %s\n", join(fap_quants).c_str(), join(bap_quants).c_str());
  std::string fl;
  for (const auto& s : flags) fl += (fl.empty() ? "" : "; ") + s;
  std::printf("new min/max: %s  (I/i/P/p = intra max/min, inter max/min sent)\n", fl.empty() ? "-" : fl.c_str());
  if (have_fap) {
    std::printf("FAP groups (first intra plane, mask type 0 none / 1 mask / 2 mask+interpolate / 3 all):\n ");
    for (int g = 1; g <= kNumFapGroups; ++g) {
      int used = 0;
      for (int n = fap_group_begin(g); n < fap_group_end(g); ++n) used += first_fap.fap_mask[n - 1];
      std::printf(" %d:type%d(%d/%d)", g, first_fap.fap_mask_type[g - 1], used, fap_group_size(g));
    }
    std::printf("\n  gender bit %d\n", first_fap.fba_suggested_gender ? 1 : 0);
    std::printf("%4s  %-22s %-5s %7s %9s %9s\n", "FAP", "name", "unit", "frames", "min", "max");
    for (int n = 1; n <= kNumFaps; ++n) {
      const Range& r = fap_ranges[n - 1];
      if (!r.frames) continue;
      std::printf("%4d  %-22s %-5s %7lld %9lld %9lld%s\n", n, fap_info(n).name, to_string(fap_info(n).unit), r.frames,
                  r.min, r.max, n <= 2 ? "  (select1)" : "");
    }
  }
  if (have_bap) {
    int used = 0;
    for (const Range& r : bap_ranges) used += r.frames > 0;
    std::printf("BAP groups (first intra plane, type 0 none / 1 mask / 3 all):\n ");
    for (int g = 1; g <= kNumBapGroups; ++g) std::printf(" %d:%d", g, first_bap.bap_mask_type[g - 1]);
    std::printf("\nBAPs used:   %d of %d\n", used, kNumBaps);
    std::vector<BapRange> table;
    for (const Range& r : bap_ranges) table.push_back({r.min, r.max, r.frames});
    std::printf("BAP dialect: %s\n", describe_bap_units(BapDialect::kMpeg4, "3.2").c_str());
    print_bap_ranges(table, bap_units(BapDialect::kMpeg4, "3.2"));
  }
  return 0;
}

}  // namespace fba::player
