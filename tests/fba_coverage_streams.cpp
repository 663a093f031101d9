// Based on: shared/spec/mpeg4-fba.md §5 (every syntax element the decoder
// supports); the streams are built plane by plane so that each element takes
// each of its values somewhere.
#include "tests/fba_coverage_streams.h"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <random>

#include "codec/atomic_file.h"
#include "codec/bap_text.h"
#include "codec/fap_text.h"
#include "codec/fba_encoder.h"
#include "codec/fba_ranges.h"
#include "fba/standard/bap_table.h"

namespace fba::test {
namespace {

using namespace fba::codec;
namespace fs = std::filesystem;

constexpr int kMaskIndex[kNumFapGroups + 1] = {0, 2, 18, 30, 38, 42, 47, 50, 60, 64, 68};

struct Plane {
  FbaPlaneSyntax syntax;
  StreamFrame frame;
};

struct Built {
  std::uint32_t object_start_code = kFbaObjectStartCode;
  double rate = 25;
  std::vector<Plane> planes;
};

// Face intra syntax: mask types per group, masks, all four flags with the widest codes.
FbaPlaneSyntax face_intra(int fap_quant, const std::array<std::uint8_t, kNumFapGroups>& types,
                          std::array<bool, kNumFaps> explicit_mask = {}) {
  FbaPlaneSyntax s;
  s.header.is_intra = true;
  s.header.fba_object_mask = kFapParamSetMask;
  s.header.is_frame_rate = true;
  s.header.frame_rate = 25;
  FapIntraSyntax& f = s.fap;
  f.fap_quant = fap_quant;
  f.fap_mask_type = types;
  for (int g = 0; g < kNumFapGroups; ++g)
    for (int i = kMaskIndex[g]; i < kMaskIndex[g + 1]; ++i)
      f.fap_mask[i] = types[g] == kMaskAll || ((types[g] == kMaskExplicit || types[g] == kMaskInterpolate) && explicit_mask[i]);
  f.minmax.is_i_new_max = f.minmax.is_i_new_min = f.minmax.is_p_new_max = f.minmax.is_p_new_min = true;
  f.minmax.i_new_max.fill(31);
  f.minmax.i_new_min.fill(31);
  f.minmax.p_new_max.fill(31);
  f.minmax.p_new_min.fill(31);
  return s;
}

FbaPlaneSyntax body_intra(int bap_quant, const std::array<std::uint8_t, kNumBapGroups>& types,
                          std::array<bool, kNumBaps> explicit_mask = {}) {
  FbaPlaneSyntax s;
  s.header.is_intra = true;
  s.header.fba_object_mask = kBapParamSetMask;
  s.header.is_frame_rate = true;
  s.header.frame_rate = 25;
  BapIntraSyntax& b = s.bap;
  b.bap_quant = bap_quant;
  b.bap_mask_type = types;
  for (int g = 1; g <= kNumBapGroups; ++g) {
    const BapGroup grp = bap_group(g);
    for (int j = 0; j < grp.size; ++j) {
      const int i = grp.baps[j] - 1;
      b.bap_mask[i] = types[g - 1] == kMaskAll || (types[g - 1] == kMaskExplicit && explicit_mask[i]);
    }
  }
  b.minmax.is_i_new_max = b.minmax.is_i_new_min = b.minmax.is_p_new_max = b.minmax.is_p_new_min = true;
  b.minmax.i_new_max.fill(31);
  b.minmax.i_new_min.fill(31);
  b.minmax.p_new_max.fill(31);
  b.minmax.p_new_min.fill(31);
  return s;
}

FbaPlaneSyntax inter(int object_mask, std::int64_t skip = 0) {
  FbaPlaneSyntax s;
  s.header.is_intra = false;
  s.header.fba_object_mask = object_mask;
  s.header.skip_frames = skip > 0;
  s.header.number_of_frames_to_skip = skip;
  return s;
}

std::array<std::uint8_t, kNumFapGroups> all_groups(std::uint8_t t) {
  std::array<std::uint8_t, kNumFapGroups> a;
  a.fill(t);
  return a;
}

// Fills the masked FAPs of `f` with a walk on the quantiser grid: intra
// values within +-lim_i steps, changes within +-lim_p steps.
class Walk {
 public:
  explicit Walk(std::uint32_t seed) : rng_(seed) {}
  void face(StreamFrame* f, const FapIntraSyntax& intra, bool is_intra, int lim_i, int lim_p) {
    f->has_fap = true;
    f->fap.mask = intra.fap_mask;
    const int fq = intra.fap_quant;
    for (int i = 2; i < kNumFaps; ++i) {
      if (!intra.fap_mask[i]) continue;
      const std::int64_t step = fap_step(i + 1, fq);
      if (is_intra) {
        q_[i] = pick(lim_i);
      } else {
        int next = q_[i] + pick(lim_p);
        if (next > lim_i || next < -lim_i) next = q_[i] - (next - q_[i]);
        q_[i] = next;
      }
      f->fap.value[i] = static_cast<std::int32_t>(q_[i] * step);
    }
    if (intra.fap_mask[0]) {
      const int b = 63 / quant_scale(fq);
      f->fap.viseme = Viseme{int(rng_() % 15), int(rng_() % 15), int(rng_() % (b + 1)) * quant_scale(fq), int(rng_() % 2)};
    }
    if (intra.fap_mask[1]) {
      const int b = 63 / quant_scale(fq);
      f->fap.expression = Expression{int(rng_() % 7), int(rng_() % (b + 1)) * quant_scale(fq), int(rng_() % 7),
                                     int(rng_() % (b + 1)) * quant_scale(fq), int(rng_() % 2), int(rng_() % 2)};
    }
  }
  void body(StreamFrame* f, const BapIntraSyntax& intra, bool is_intra, int lim_i, int lim_p) {
    f->has_bap = true;
    f->bap.mask = intra.bap_mask;
    for (int i = 0; i < kNumBaps; ++i) {
      if (!intra.bap_mask[i]) continue;
      const std::int64_t step = bap_step(i + 1, intra.bap_quant);
      if (is_intra) {
        b_[i] = pick(lim_i);
      } else {
        int next = b_[i] + pick(lim_p);
        if (next > lim_i || next < -lim_i) next = b_[i] - (next - b_[i]);
        b_[i] = next;
      }
      f->bap.value[i] = static_cast<std::int32_t>(b_[i] * step);
    }
  }

 private:
  int pick(int lim) { return static_cast<int>(rng_() % (2 * lim + 1)) - lim; }
  std::mt19937 rng_;
  std::array<int, kNumFaps> q_{};
  std::array<int, kNumBaps> b_{};
};

// A face stream: intra planes where `is_intra(k)`, syntax from `intra_of(k)`.
Built face_stream(int frames, std::uint32_t seed, const std::function<bool(int)>& is_intra,
                  const std::function<FbaPlaneSyntax(int)>& intra_of, int lim_i = 12, int lim_p = 3) {
  Built b;
  Walk w(seed);
  FapIntraSyntax cur;
  for (int k = 0; k < frames; ++k) {
    Plane p;
    const bool intra = is_intra(k);
    if (intra) {
      p.syntax = intra_of(k);
      cur = p.syntax.fap;
    } else {
      p.syntax = inter(kFapParamSetMask);
    }
    w.face(&p.frame, cur, intra, lim_i, lim_p);
    b.planes.push_back(p);
  }
  return b;
}

// --- the streams -----------------------------------------------------------

Built mask_types() {
  // 4 intra planes: group g has mask type (g + k) % 4 in intra plane k, so every
  // group shows every type; explicit masks alternate FAPs.
  return face_stream(
      40, 1, [](int k) { return k % 10 == 0; },
      [](int k) {
        std::array<std::uint8_t, kNumFapGroups> t;
        for (int g = 0; g < kNumFapGroups; ++g) t[g] = static_cast<std::uint8_t>((g + k / 10) % 4);
        std::array<bool, kNumFaps> m{};
        for (int i = 0; i < kNumFaps; ++i) m[i] = (i + k / 10) % 2 == 0;
        return face_intra(1, t, m);
      });
}

Built skip_frames() {
  Built b = face_stream(8, 2, [](int k) { return k == 0; }, [](int) { return face_intra(1, all_groups(kMaskAll)); });
  const std::int64_t skips[8] = {3, 1, 14, 15, 16, 30, 31, 100};  // 15 and more need several 4-bit pieces
  std::int64_t fn = -1;
  for (int k = 0; k < 8; ++k) {
    b.planes[k].syntax.header.skip_frames = true;
    b.planes[k].syntax.header.number_of_frames_to_skip = skips[k];
    fn += 1 + skips[k];
    b.planes[k].frame.frame_number = fn;
  }
  return b;
}

Built time_codes() {
  Built b = face_stream(60, 3, [](int k) { return k % 25 == 0; },
                        [](int k) {
                          FbaPlaneSyntax s = face_intra(1, all_groups(kMaskAll));
                          s.header.is_time_code = true;
                          s.header.time_code_hours = 10;
                          s.header.time_code_minutes = 59;
                          s.header.time_code_seconds = 57 + k / 25;
                          return s;
                        });
  return b;
}

Built rate_29_97() {
  Built b = face_stream(30, 4, [](int k) { return k == 0 || k == 20; },
                        [](int) {
                          FbaPlaneSyntax s = face_intra(1, all_groups(kMaskAll));
                          s.header.frame_rate = 30;
                          s.header.frequency_offset = true;
                          return s;
                        });
  b.rate = 30000.0 / 1001.0;
  return b;
}

Built rate_12_5() {
  Built b = face_stream(20, 5, [](int k) { return k == 0; },
                        [](int) {
                          FbaPlaneSyntax s = face_intra(1, all_groups(kMaskAll));
                          s.header.frame_rate = 12;
                          s.header.seconds = 8;  // + 8/16
                          return s;
                        });
  b.rate = 12.5;
  return b;
}

Built no_rate() {
  Built b = face_stream(10, 6, [](int k) { return k == 0; },
                        [](int) {
                          FbaPlaneSyntax s = face_intra(1, all_groups(kMaskAll));
                          s.header.is_frame_rate = false;
                          return s;
                        });
  b.rate = kDefaultFrameRate;
  return b;
}

Built legacy_start_codes() {
  Built b = face_stream(12, 7, [](int k) { return k % 6 == 0; }, [](int) { return face_intra(1, all_groups(kMaskAll)); });
  b.object_start_code = kFbaObjectStartCodeOld;
  for (int k = 0; k < 12; ++k)
    if (k % 3 == 0) b.planes[k].syntax.header.plane_start_code = k % 2 ? kFbaObjectPlaneStartCode : kFbaObjectPlaneStartCodeOld;
  return b;
}

Built minmax_flags() {
  // 16 intra planes, flag combination k (bit 3 I max, 2 I min, 1 P max, 0 P min):
  // unsent ranges keep their defaults (first plane) or previous values. Codes
  // vary so the ranges change; values stay inside the smallest ranges used.
  Built b;
  Walk w(8);
  for (int k = 0; k < 16 * 4; ++k) {
    Plane p;
    if (k % 4 == 0) {
      const int c = k / 4;
      p.syntax = face_intra(1, all_groups(kMaskAll));
      auto& m = p.syntax.fap.minmax;
      m.is_i_new_max = c & 8;
      m.is_i_new_min = c & 4;
      m.is_p_new_max = c & 2;
      m.is_p_new_min = c & 1;
      m.i_new_max.fill(static_cast<std::uint8_t>(2 + c % 5));
      m.i_new_min.fill(static_cast<std::uint8_t>(2 + (c + 1) % 5));
      m.p_new_max.fill(static_cast<std::uint8_t>(1 + c % 3));
      m.p_new_min.fill(static_cast<std::uint8_t>(1 + (c + 2) % 3));
    } else {
      p.syntax = inter(kFapParamSetMask);
    }
    FapIntraSyntax cur = k % 4 == 0 ? p.syntax.fap : b.planes[k - k % 4].syntax.fap;
    w.face(&p.frame, cur, k % 4 == 0, 12, 4);  // within every range used (and the defaults)
    b.planes.push_back(p);
  }
  return b;
}

Built quant(int q) {
  return face_stream(
      50, 100 + q, [](int k) { return k == 0; },
      [q](int) { return face_intra(q, all_groups(kMaskAll)); }, std::max(1, 24 / quant_scale(q)),
      std::max(1, 6 / quant_scale(q)));
}

Built viseme_expression() {
  std::array<std::uint8_t, kNumFapGroups> t = all_groups(kMaskNone);
  t[0] = kMaskAll;
  t[6] = kMaskAll;  // head rotation too
  return face_stream(60, 9, [](int k) { return k % 30 == 0; }, [t](int) { return face_intra(1, t); });
}

Built model_rescale() {
  // 16500 P planes of one FAP with 121 symbols: its model's total reaches
  // 16383 and is halved, more than once for the viseme models' 29 symbols.
  std::array<std::uint8_t, kNumFapGroups> t = all_groups(kMaskNone);
  std::array<bool, kNumFaps> m{};
  m[0] = true;  // viseme
  m[2] = true;  // open_jaw
  t[0] = kMaskExplicit;
  t[1] = kMaskExplicit;
  Built b = face_stream(16500, 10, [](int k) { return k == 0; },
                        [&](int) {
                          FbaPlaneSyntax s = face_intra(1, t, m);
                          s.fap.minmax.p_new_max[2] = 1;  // 60/QP... in quantized units: +-60
                          s.fap.minmax.p_new_min[2] = 1;
                          return s;
                        },
                        12, 3);
  return b;
}

Built intra_refresh() {
  return face_stream(50, 11, [](int k) { return k % 10 == 0; }, [](int) { return face_intra(1, all_groups(kMaskAll)); });
}

Built body_only(int bap_quant, std::uint32_t seed) {
  Built b;
  Walk w(seed);
  BapIntraSyntax cur;
  for (int k = 0; k < 30; ++k) {
    Plane p;
    const bool intra = k % 15 == 0;
    if (intra) {
      std::array<std::uint8_t, kNumBapGroups> t;
      for (int g = 0; g < kNumBapGroups; ++g) t[g] = static_cast<std::uint8_t>(((g + k / 15) % 3 == 2) ? 3 : (g + k / 15) % 3);
      std::array<bool, kNumBaps> m{};
      for (int i = 0; i < kNumBaps; ++i) m[i] = (i % 3) != 0;
      p.syntax = body_intra(bap_quant, t, m);
      cur = p.syntax.bap;
    } else {
      p.syntax = inter(kBapParamSetMask);
    }
    w.body(&p.frame, cur, intra, std::max(1, 24 / quant_scale(bap_pred_scale(bap_quant))), 4);
    b.planes.push_back(p);
  }
  return b;
}

Built face_body() {
  // Intra face+body, then P planes with face+body, face only, body only.
  Built b;
  Walk w(12);
  FbaPlaneSyntax fi = face_intra(1, all_groups(kMaskAll));
  FbaPlaneSyntax bi = body_intra(1, [] {
    std::array<std::uint8_t, kNumBapGroups> t;
    t.fill(kMaskNone);
    t[18] = kMaskAll;  // BAPs 181-186 like the real streams
    t[0] = kMaskAll;
    return t;
  }());
  for (int k = 0; k < 40; ++k) {
    Plane p;
    const bool intra = k % 20 == 0;
    const int mask = intra ? 3 : 1 + k % 3;
    if (intra) {
      p.syntax = fi;
      p.syntax.header.fba_object_mask = 3;
      p.syntax.bap = bi.bap;
    } else {
      p.syntax = inter(mask);
    }
    if (mask & 1) w.face(&p.frame, fi.fap, intra, 12, 3);
    if (mask & 2) w.body(&p.frame, bi.bap, intra, 12, 3);
    b.planes.push_back(p);
  }
  return b;
}

struct Entry {
  CoverageStream info;
  std::function<Built()> build;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> kEntries = {
      {{"mask_types", "fap_mask_type 0, 1, 2, 3 in every FAP group (4 intra planes), explicit group masks"}, mask_types},
      {{"skip_frames", "skip_frames with 1, 3, 14, 15, 16, 30, 31, 100 frames (runs of 15+ use several 4-bit pieces)"}, skip_frames},
      {{"time_codes", "time_code in intra planes (10:59:57, 10:59:58, 10:59:59), P planes between"}, time_codes},
      {{"rate_29_97", "frame_rate 30 with frequency_offset (30000/1001 fps), two intra planes"}, rate_29_97},
      {{"rate_12_5", "frame_rate 12 + seconds 8/16 = 12.5 fps"}, rate_12_5},
      {{"no_rate", "no frame rate signalled (is_frame_rate 0): default 30 fps"}, no_rate},
      {{"legacy_start_codes", "legacy object start code 0x101, plane start codes 0x103 and 0x1BB on some planes"}, legacy_start_codes},
      {{"minmax_flags", "all 16 combinations of is_i_new_max/min, is_p_new_max/min; ranges kept when not sent"}, minmax_flags},
      {{"quant_0", "fap_quant 0 (no quantisation), all 66 low-level FAPs"}, [] { return quant(0); }},
      {{"quant_1", "fap_quant 1, all 66 low-level FAPs"}, [] { return quant(1); }},
      {{"quant_7", "fap_quant 7, all 66 low-level FAPs"}, [] { return quant(7); }},
      {{"quant_31", "fap_quant 31, all 66 low-level FAPs"}, [] { return quant(31); }},
      {{"viseme_expression", "FAP 1 and 2 with every field (selects, blend, intensities, viseme_def, init_face, expression_def), intra and P, with head rotation"}, viseme_expression},
      {{"model_rescale", "16500 P planes: adaptive models reach the 16383 total and are rescaled"}, model_rescale},
      {{"intra_refresh", "an intra plane every 10 frames (models and ranges reset)"}, intra_refresh},
      {{"body_only", "body-only planes (fba_object_mask 2), bap_mask_type 0/1/3 in all 24 groups, bap_quant 1"}, [] { return body_only(1, 13); }},
      {{"body_quant_0", "body-only planes, bap_quant 0 (no quantisation)"}, [] { return body_only(0, 14); }},
      {{"body_quant_9", "body-only planes, bap_quant 9 (prediction scale 17)"}, [] { return body_only(9, 15); }},
      {{"face_body", "face+body intra planes, then P planes with face+body, face only and body only"}, face_body},
  };
  return kEntries;
}

}  // namespace

const std::vector<CoverageStream>& coverage_streams() {
  static const std::vector<CoverageStream> kList = [] {
    std::vector<CoverageStream> v;
    for (const Entry& e : entries()) v.push_back(e.info);
    return v;
  }();
  return kList;
}

Status write_coverage_streams(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "expected", ec);
  if (ec) return Status::error(Errc::kIoError, dir + ": cannot create: " + ec.message());
  for (const Entry& e : entries()) {
    Built b = e.build();
    // Frame numbers: consecutive unless a plane skips.
    std::int64_t fn = -1;
    for (Plane& p : b.planes) {
      fn += 1 + p.syntax.header.number_of_frames_to_skip;
      p.frame.frame_number = fn;
      p.frame.fap.frame_number = fn;
      p.frame.bap.frame_number = fn;
    }
    BitWriter bits;
    FbaPlaneWriter w(&bits);
    w.begin(b.object_start_code);
    for (const Plane& p : b.planes) {
      Status s = w.write_plane(p.syntax, p.frame);
      if (!s) return Status::error(s.code, std::string(e.info.name) + ": " + s.message);
      // The decoder must return the source exactly (values are on the grid).
      if (p.frame.has_fap && !(w.reconstructed_fap() == p.frame.fap))
        return Status::error(Errc::kInvalidArgument, std::string(e.info.name) + ": a FAP value is off its grid");
      if (p.frame.has_bap && !(w.reconstructed_bap() == p.frame.bap))
        return Status::error(Errc::kInvalidArgument, std::string(e.info.name) + ": a BAP value is off its grid");
    }
    w.end();
    AtomicFile out;
    const std::string base = (fs::path(dir) / e.info.name).string();
    if (Status s = out.open(base + ".fba"); !s) return s;
    out.write(bits.bytes().data(), bits.bytes().size());
    if (Status s = out.commit(); !s) return s;
    const std::string comment = std::string("expected decode of ") + e.info.name + ".fba: " + e.info.what;
    const std::string exp = (fs::path(dir) / "expected" / e.info.name).string();
    bool any_face = false, any_body = false;
    for (const Plane& p : b.planes) {
      any_face |= p.frame.has_fap;
      any_body |= p.frame.has_bap;
    }
    if (any_face) {
      FapTextWriter t;
      if (Status s = t.open(exp + ".fap", e.info.name, b.rate, comment); !s) return s;
      for (const Plane& p : b.planes)
        if (p.frame.has_fap)
          if (Status s = t.write(p.frame.fap); !s) return s;
      if (Status s = t.finish(); !s) return s;
    }
    if (any_body) {
      BapTextWriter t;
      if (Status s = t.open(exp + ".bap", e.info.name, b.rate, comment); !s) return s;
      for (const Plane& p : b.planes)
        if (p.frame.has_bap)
          if (Status s = t.write(p.frame.bap); !s) return s;
      if (Status s = t.finish(); !s) return s;
    }
  }
  return Status::success();
}

}  // namespace fba::test
