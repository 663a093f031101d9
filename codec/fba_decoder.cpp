// Based on: shared/spec/mpeg4-fba.md §5.1-5.7 and Appendix A: the syntax of
// the visage|SDK FBA decoder (FBADecoder.cpp: fba_object_plane_header(),
// fba_object_plane_data(), decode_new_minmax(), decode_ifap(), decode_pfap(),
// decode_viseme(), decode_expression(), the BAP counterparts), which decodes
// all 79 public sample streams. Parse functions carry the spec's names.
#include "codec/fba_decoder.h"

#include <cmath>
#include <cstdlib>

namespace fba::codec {
namespace {

// First 0-based FAP index of each of the 10 groups, and the end (mask_index[]).
constexpr int kMaskIndex[kNumFapGroups + 1] = {0, 2, 18, 30, 38, 42, 47, 50, 60, 64, 68};
// A reconstructed value beyond this is a runaway prediction (corrupt stream).
constexpr std::int64_t kValueLimit = std::int64_t{1} << 28;

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

}  // namespace

FbaDecoder::FbaDecoder() = default;

Status FbaDecoder::open_file(const std::string& path) {
  Status s = in_.open_file(path);
  if (!s) return status_ = s;
  return start(path);
}

Status FbaDecoder::open_memory(const std::uint8_t* data, size_t size, const std::string& name) {
  in_.open_memory(data, size);
  return start(name);
}

Status FbaDecoder::start(const std::string& name) {
  name_ = name;
  status_ = Status::success();
  done_ = false;
  have_fap_intra_ = have_bap_intra_ = false;
  ranges_.reset();
  fap_ = FapFrame{};
  bap_ = BapFrame{};
  frame_number_ = -1;
  frames_ = 0;
  frame_rate_ = kDefaultFrameRate;
  rate_signalled_ = false;
  time_base_ms_ = 0;
  if (in_.at_end()) {
    fail(in_.io_error() ? Errc::kIoError : Errc::kSyntax, 0, "empty file (no fba_object start code)");
    return status_;
  }
  // fba_object(): fba_object_start_code (or the legacy face_object start code 0x101).
  object_start_code_ = in_.read(32);
  if (in_.overrun() || (object_start_code_ != kFbaObjectStartCode &&
                        object_start_code_ != kFbaObjectStartCodeOld)) {
    fail(Errc::kSyntax, 0, "not an FBA stream: expected fba_object_start_code 0x000001BA, found " +
                               (in_.overrun() ? std::string("end of file") : hex32(object_start_code_)));
    return status_;
  }
  return status_;
}

// The single error exit: records "NAME: bit N: what" and stops decoding.
bool FbaDecoder::fail(Errc code, std::uint64_t bit, const std::string& what) {
  if (status_.ok()) {
    if (in_.io_error()) code = Errc::kIoError;
    status_ = Status::error(code, name_ + ": bit " + std::to_string(bit) + ": " + what);
  }
  done_ = true;
  return false;
}

bool FbaDecoder::check_read(const char* element, std::uint64_t /*start_bit*/) {
  if (!in_.overrun()) return true;
  return fail(Errc::kTruncated, in_.overrun_bit(),
              std::string("stream ends inside ") + element + " (frame " +
                  std::to_string(frames_) + ")");
}

bool FbaDecoder::marker_bit(const char* where) {
  const std::uint64_t at = in_.position();
  if (in_.read_bit() == 1) return true;
  if (in_.overrun()) return check_read(where, at);
  return fail(Errc::kCorrupt, at, std::string("marker_bit is 0 ") + where);
}

// nextbits_bytealigned(): the 32 bits after the stuffing that next_start_code()
// would skip (a whole byte when already aligned). Zeros past the end.
//
// Every start code begins 0x00 0x00 0x01, so the bytes are looked at only as
// long as they can still begin one: the low bytes of the result are then left
// 0, which no caller can mistake for a start code. A live stream (a pipe, a
// socket) can then decode a plane without waiting for the first 4 bytes after
// its start, which for small P planes belong to the planes after it.
std::uint32_t FbaDecoder::nextbits_bytealigned() {
  const std::uint64_t here = in_.position();
  const std::uint64_t at = (here & 7) == 0 ? here + 8 : (here + 7) & ~std::uint64_t{7};
  in_.seek(at);
  std::uint32_t v = 0;
  for (int bytes = 1; bytes <= 4; ++bytes) {
    v = in_.peek(8 * bytes) << (32 - 8 * bytes);
    if (bytes == 3 ? (v >> 8) != 1u : bytes < 3 && v != 0u) break;
  }
  in_.seek(here);
  return v;
}

void FbaDecoder::next_start_code() {
  const std::uint64_t here = in_.position();
  in_.seek((here & 7) == 0 ? here + 8 : (here + 7) & ~std::uint64_t{7});
}

bool FbaDecoder::next_frame(FbaFrame* out) {
  if (done_) return false;
  const std::uint64_t here = in_.position();
  // End of the object: stuffing then the end code.
  if (nextbits_bytealigned() == kFbaObjectEndCode) {
    const std::uint64_t stuff_at = in_.position();
    // next_start_code() stuffing must be 0 then 1s (0111 1111 when aligned).
    const int n = (stuff_at & 7) == 0 ? 8 : static_cast<int>(8 - (stuff_at & 7));
    const std::uint32_t stuffing = in_.read(n);
    if (stuffing != (1u << (n - 1)) - 1u)
      return fail(Errc::kCorrupt, stuff_at, "bad stuffing before the end code");
    in_.read(32);
    done_ = true;
    if (!in_.at_end())
      return fail(Errc::kSyntax, in_.position(), "trailing data after the end code 0x000001B1");
    return false;
  }
  // Missing end code: nothing but (at most) stuffing left.
  std::uint64_t left = 0;
  const int to_boundary = (here & 7) == 0 ? 8 : static_cast<int>(8 - (here & 7));
  if (in_.bits_left_at_most(static_cast<std::uint64_t>(to_boundary), &left))
    return fail(Errc::kTruncated, here + left,
                "stream ends without the end code 0x000001B1 (after " + std::to_string(frames_) +
                    " frames)");
  return fba_object_plane(out);
}

bool FbaDecoder::fba_object_plane(FbaFrame* out) {
  if (!fba_object_plane_header()) return false;
  const FbaObjectPlaneHeader& h = plane_.header;

  // Frame numbering and time.
  const std::int64_t previous = frame_number_;
  frame_number_ = (frame_number_ < 0 ? 0 : frame_number_ + 1) + h.number_of_frames_to_skip;
  double time_ms;
  if (h.is_time_code) {
    time_ms = (3600.0 * h.time_code_hours + 60.0 * h.time_code_minutes + h.time_code_seconds) * 1000.0;
  } else {
    // Running time: a rate change affects only the frames after it.
    time_ms = previous < 0 ? frame_number_ * 1000.0 / frame_rate_
                           : time_base_ms_ + (frame_number_ - previous) * 1000.0 / frame_rate_;
  }
  time_base_ms_ = time_ms;

  const bool face = (h.fba_object_mask & kFapParamSetMask) != 0;
  const bool body = (h.fba_object_mask & kBapParamSetMask) != 0;
  if (face) {
    if (h.is_intra) {
      if (!fap_intra_params()) return false;
    } else if (!have_fap_intra_) {
      return fail(Errc::kCorrupt, in_.position(),
                  "predictive face plane before any intra face plane");
    }
    const bool intra = h.is_intra;
    if (fap_intra_.fap_mask[0] && !decode_viseme(intra)) return false;
    if (fap_intra_.fap_mask[1] && !decode_expression(intra)) return false;
    if (!decode_fap_values(intra)) return false;
  }
  if (body) {
    if (h.is_intra) {
      if (!bap_intra_params()) return false;
    } else if (!have_bap_intra_) {
      return fail(Errc::kCorrupt, in_.position(),
                  "predictive body plane before any intra body plane");
    }
    if (!decode_bap_values(h.is_intra)) return false;
  }

  out->frame_number = frame_number_;
  out->time_ms = time_ms;
  out->is_intra = h.is_intra;
  out->has_fap = face;
  out->has_bap = body;
  if (face) {
    fap_.frame_number = frame_number_;
    out->fap = fap_;
  }
  if (body) {
    bap_.frame_number = frame_number_;
    out->bap = bap_;
  }
  ++frames_;
  return true;
}

bool FbaDecoder::fba_object_plane_header() {
  FbaObjectPlaneHeader& h = plane_.header;
  const std::uint64_t start = in_.position();
  h = FbaObjectPlaneHeader{};
  const std::uint32_t code = nextbits_bytealigned();
  if (code == kFbaObjectPlaneStartCode || code == kFbaObjectPlaneStartCodeOld) {
    next_start_code();
    h.plane_start_code = in_.read(32);
  } else if ((code >> 8) == 1 && code != kFbaObjectEndCode) {
    // Another start code where a plane should be: report it rather than parse garbage.
    // (Only when stuffing precedes it, i.e. the bits to the boundary are 0 then 1s.)
    const std::uint64_t here = in_.position();
    const int n = (here & 7) == 0 ? 8 : static_cast<int>(8 - (here & 7));
    if (in_.peek(n) == (1u << (n - 1)) - 1u)
      return fail(Errc::kSyntax, (here + n) & ~std::uint64_t{7},
                  "unexpected start code " + hex32(code) + " where a plane should start");
  }
  h.is_intra = in_.read_bit() != 0;
  h.fba_object_mask = static_cast<int>(in_.read(2));
  if (!check_read("fba_object_plane_header", start)) return false;
  if (h.fba_object_mask == 0)
    return fail(Errc::kCorrupt, in_.position() - 2, "fba_object_mask is 0 (neither face nor body)");
  // Frame rate and time code: intra planes, once (before the face part when present).
  if (h.is_intra && !decode_frame_rate_and_time()) return false;
  if (!decode_skip_frames()) return false;
  return check_read("fba_object_plane_header", start);
}

bool FbaDecoder::decode_frame_rate_and_time() {
  FbaObjectPlaneHeader& h = plane_.header;
  const std::uint64_t start = in_.position();
  h.is_frame_rate = in_.read_bit() != 0;
  if (h.is_frame_rate) {
    h.frame_rate = static_cast<int>(in_.read(8));
    h.seconds = static_cast<int>(in_.read(4));
    h.frequency_offset = in_.read_bit() != 0;
    if (!check_read("frame_rate", start)) return false;
    if (h.rate() <= 0) return fail(Errc::kCorrupt, start + 1, "frame rate 0");
    frame_rate_ = h.rate();
    rate_signalled_ = true;
  }
  h.is_time_code = in_.read_bit() != 0;
  if (h.is_time_code) {
    h.time_code_hours = static_cast<int>(in_.read(5));
    h.time_code_minutes = static_cast<int>(in_.read(6));
    if (!marker_bit("in time_code")) return false;
    h.time_code_seconds = static_cast<int>(in_.read(6));
  }
  return check_read("time_code", start);
}

bool FbaDecoder::decode_skip_frames() {
  FbaObjectPlaneHeader& h = plane_.header;
  const std::uint64_t start = in_.position();
  h.skip_frames = in_.read_bit() != 0;
  h.number_of_frames_to_skip = 0;
  if (h.skip_frames) {
    std::uint32_t piece;
    do {
      piece = in_.read(4);
      h.number_of_frames_to_skip += piece;
      if (!check_read("number_of_frames_to_skip", start)) return false;
      if (h.number_of_frames_to_skip > (std::int64_t{1} << 40))
        return fail(Errc::kCorrupt, start, "number_of_frames_to_skip runs away");
    } while (piece == 15);
  }
  return check_read("skip_frames", start);
}

bool FbaDecoder::fap_intra_params() {
  FapIntraSyntax& f = plane_.fap;
  const std::uint64_t start = in_.position();
  f = FapIntraSyntax{};
  f.fap_quant = static_cast<int>(in_.read(5));
  for (int g = 0; g < kNumFapGroups; ++g) {
    if (!marker_bit("before fap_mask_type")) return false;
    f.fap_mask_type[g] = static_cast<std::uint8_t>(in_.read(2));
    const int b = kMaskIndex[g], e = kMaskIndex[g + 1];
    if (f.fap_mask_type[g] == kMaskExplicit || f.fap_mask_type[g] == kMaskInterpolate) {
      for (int i = b; i < e; ++i) f.fap_mask[i] = in_.read_bit() != 0;
    } else if (f.fap_mask_type[g] == kMaskAll) {
      for (int i = b; i < e; ++i) f.fap_mask[i] = true;
    }
  }
  f.fba_suggested_gender = in_.read_bit() != 0;
  const std::uint64_t ct_at = in_.position();
  f.coding_type = static_cast<int>(in_.read_bit());
  if (!check_read("face intra parameters", start)) return false;
  if (f.coding_type == 1)
    return fail(Errc::kUnsupported, ct_at,
                "coding_type 1 (DCT segment coding) is not supported: it has no public description");
  f.minmax.is_i_new_max = in_.read_bit() != 0;
  f.minmax.is_i_new_min = in_.read_bit() != 0;
  f.minmax.is_p_new_max = in_.read_bit() != 0;
  f.minmax.is_p_new_min = in_.read_bit() != 0;
  if (!check_read("face intra parameters", start)) return false;

  if (!fap_new_minmax()) return false;
  ranges_.apply_fap_intra(f);

  // Fresh models every intra frame (init_arith()).
  for (int i = 0; i < kNumFaps; ++i) {
    if (!f.fap_mask[i] || i < 2) continue;
    const ParamRange& r = ranges_.fap(i);
    fap_p_model_[i].init(r.p_max - r.p_min + 1);
  }
  for (int k = 0; k < kNumVe; ++k) ve_p_model_[k].init(ranges_.ve(k).p_max - ranges_.ve(k).p_min + 1);
  fap_intra_ = f;
  have_fap_intra_ = true;
  // Unmasked FAPs carry nothing in this plane.
  fap_.mask = f.fap_mask;
  return true;
}

bool FbaDecoder::fap_new_minmax() {
  FapIntraSyntax& f = plane_.fap;
  const std::uint64_t start = in_.position();
  const bool flags[4] = {f.minmax.is_i_new_max, f.minmax.is_i_new_min, f.minmax.is_p_new_max,
                         f.minmax.is_p_new_min};
  std::array<std::uint8_t, kNumFaps>* codes[4] = {&f.minmax.i_new_max, &f.minmax.i_new_min,
                                                  &f.minmax.p_new_max, &f.minmax.p_new_min};
  for (int k = 0; k < 4; ++k) {
    if (!flags[k]) continue;
    // FAPs 3..68; a marker bit before every 4th FAP of a group, masked or not.
    for (int g = 1; g < kNumFapGroups; ++g) {
      for (int i = kMaskIndex[g], j = 0; i < kMaskIndex[g + 1]; ++i, ++j) {
        if ((j & 3) == 0 && !marker_bit("in new min/max ranges")) return false;
        if (f.fap_mask[i]) (*codes[k])[i] = static_cast<std::uint8_t>(in_.read(5));
      }
    }
  }
  return check_read("new min/max ranges", start);
}

int FbaDecoder::decode_symbol(ArithModel* model, bool adapt) {
  const int s = ar_.decode(*model);
  if (adapt) model->update(s);
  return s;
}

bool FbaDecoder::end_segment(const char* what) {
  Status s = ar_.finish();
  // Bits the look-ahead wanted beyond the end of the stream do not matter:
  // the flush bits make the symbols independent of them.
  in_.forgive_overrun_from(in_.position());
  if (!s) return fail(Errc::kCorrupt, in_.position(), s.message.substr(s.message.find(": ") + 2));
  return check_read(what, in_.position());
}

bool FbaDecoder::decode_viseme(bool intra) {
  const int fq = fap_intra_.fap_quant;
  ar_.reset(&in_);
  int q[3];
  for (int k = 0; k < 3; ++k) {
    const ParamRange& r = ranges_.ve(k);
    if (intra) {
      q[k] = ar_.decode_uniform(r.i_max - r.i_min + 1) + r.i_min;
    } else {
      q[k] = decode_symbol(&ve_p_model_[k], true) + r.p_min;
    }
  }
  if (!end_segment("viseme")) return false;
  Viseme& v = fap_.viseme;
  const int blend = q[2] * quant_scale(fq);
  if (intra) {
    v.viseme_select1 = q[0];
    v.viseme_select2 = q[1];
    v.viseme_blend = blend;
  } else {
    v.viseme_select1 += q[0];
    v.viseme_select2 += q[1];
    v.viseme_blend += blend;
    if (std::abs(v.viseme_select1) > kValueLimit || std::abs(v.viseme_select2) > kValueLimit ||
        std::abs(v.viseme_blend) > kValueLimit)
      return fail(Errc::kCorrupt, in_.position(), "viseme value runs away");
  }
  v.viseme_def = static_cast<int>(in_.read_bit());
  return check_read("viseme_def", in_.position());
}

bool FbaDecoder::decode_expression(bool intra) {
  const int fq = fap_intra_.fap_quant;
  ar_.reset(&in_);
  int q[4];
  for (int k = 0; k < 4; ++k) {
    const ParamRange& r = ranges_.ve(3 + k);
    if (intra) {
      q[k] = ar_.decode_uniform(r.i_max - r.i_min + 1) + r.i_min;
    } else {
      q[k] = decode_symbol(&ve_p_model_[3 + k], true) + r.p_min;
    }
  }
  if (!end_segment("expression")) return false;
  Expression& e = fap_.expression;
  const int i1 = q[1] * quant_scale(fq);
  const int i2 = q[3] * quant_scale(fq);
  if (intra) {
    e.expression_select1 = q[0];
    e.expression_intensity1 = i1;
    e.expression_select2 = q[2];
    e.expression_intensity2 = i2;
  } else {
    e.expression_select1 += q[0];
    e.expression_intensity1 += i1;
    e.expression_select2 += q[2];
    e.expression_intensity2 += i2;
    if (std::abs(e.expression_select1) > kValueLimit || std::abs(e.expression_intensity1) > kValueLimit ||
        std::abs(e.expression_select2) > kValueLimit || std::abs(e.expression_intensity2) > kValueLimit)
      return fail(Errc::kCorrupt, in_.position(), "expression value runs away");
  }
  e.init_face = static_cast<int>(in_.read_bit());
  e.expression_def = static_cast<int>(in_.read_bit());
  return check_read("expression_def", in_.position());
}

bool FbaDecoder::decode_fap_values(bool intra) {
  const int fq = fap_intra_.fap_quant;
  ar_.reset(&in_);
  for (int i = 2; i < kNumFaps; ++i) {
    if (!fap_intra_.fap_mask[i]) continue;
    const ParamRange& r = ranges_.fap(i);
    const std::int64_t step = fap_step(i + 1, fq);
    if (intra) {
      const int q = ar_.decode_uniform(r.i_max - r.i_min + 1) + r.i_min;
      fap_.value[i] = static_cast<std::int32_t>(q * step);
    } else {
      const int q = decode_symbol(&fap_p_model_[i], true) + r.p_min;
      const std::int64_t v = fap_.value[i] + q * step;
      if (v > kValueLimit || v < -kValueLimit)
        return fail(Errc::kCorrupt, in_.position(),
                    "FAP " + std::to_string(i + 1) + " value runs away (" + std::to_string(v) + ")");
      fap_.value[i] = static_cast<std::int32_t>(v);
    }
  }
  return end_segment("face values");
}

bool FbaDecoder::bap_intra_params() {
  BapIntraSyntax& b = plane_.bap;
  const std::uint64_t start = in_.position();
  b = BapIntraSyntax{};
  b.bap_quant = static_cast<int>(in_.read(5));
  for (int g = 1; g <= kNumBapGroups; ++g) {
    if (!marker_bit("before bap_mask_type")) return false;
    const std::uint64_t at = in_.position();
    b.bap_mask_type[g - 1] = static_cast<std::uint8_t>(in_.read(2));
    const BapGroup grp = bap_group(g);
    if (b.bap_mask_type[g - 1] == kMaskExplicit) {
      for (int j = 0; j < grp.size; ++j) b.bap_mask[grp.baps[j] - 1] = in_.read_bit() != 0;
    } else if (b.bap_mask_type[g - 1] == kMaskAll) {
      for (int j = 0; j < grp.size; ++j) b.bap_mask[grp.baps[j] - 1] = true;
    } else if (b.bap_mask_type[g - 1] == kMaskInterpolate && !in_.overrun()) {
      return fail(Errc::kSyntax, at, "bap_mask_type 2 in BAP group " + std::to_string(g) +
                                         " (only 0, 1, 3 are legal)");
    }
  }
  b.fba_suggested_gender = in_.read_bit() != 0;
  const std::uint64_t ct_at = in_.position();
  b.coding_type = static_cast<int>(in_.read_bit());
  if (!check_read("body intra parameters", start)) return false;
  if (b.coding_type == 1)
    return fail(Errc::kUnsupported, ct_at,
                "coding_type 1 (DCT segment coding) is not supported: it has no public description");
  b.minmax.is_i_new_max = in_.read_bit() != 0;
  b.minmax.is_i_new_min = in_.read_bit() != 0;
  b.minmax.is_p_new_max = in_.read_bit() != 0;
  b.minmax.is_p_new_min = in_.read_bit() != 0;
  if (!check_read("body intra parameters", start)) return false;
  if (!bap_new_minmax()) return false;
  Status rs = ranges_.apply_bap_intra(b);
  if (!rs) return fail(rs.code, in_.position(), rs.message);
  for (int i = 0; i < kNumBaps; ++i) {
    if (!b.bap_mask[i]) continue;
    const ParamRange& r = ranges_.bap(i);
    bap_p_model_[i].init(r.p_max - r.p_min + 1);
  }
  bap_intra_ = b;
  have_bap_intra_ = true;
  bap_.mask = b.bap_mask;
  return true;
}

bool FbaDecoder::bap_new_minmax() {
  BapIntraSyntax& b = plane_.bap;
  const std::uint64_t start = in_.position();
  const bool flags[4] = {b.minmax.is_i_new_max, b.minmax.is_i_new_min, b.minmax.is_p_new_max,
                         b.minmax.is_p_new_min};
  std::array<std::uint8_t, kNumBaps>* codes[4] = {&b.minmax.i_new_max, &b.minmax.i_new_min,
                                                  &b.minmax.p_new_max, &b.minmax.p_new_min};
  for (int k = 0; k < 4; ++k) {
    if (!flags[k]) continue;
    // Group by group in coding order; a marker bit before every 4th BAP of a group.
    for (int g = 1; g <= kNumBapGroups; ++g) {
      const BapGroup grp = bap_group(g);
      for (int j = 0; j < grp.size; ++j) {
        if ((j & 3) == 0 && !marker_bit("in BAP new min/max ranges")) return false;
        const int i = grp.baps[j] - 1;
        if (b.bap_mask[i]) (*codes[k])[i] = static_cast<std::uint8_t>(in_.read(5));
      }
    }
  }
  return check_read("BAP new min/max ranges", start);
}

bool FbaDecoder::decode_bap_values(bool intra) {
  ar_.reset(&in_);
  for (int g = 1; g <= kNumBapGroups; ++g) {
    const BapGroup grp = bap_group(g);
    for (int j = 0; j < grp.size; ++j) {
      const int i = grp.baps[j] - 1;
      if (!bap_intra_.bap_mask[i]) continue;
      const ParamRange& r = ranges_.bap(i);
      const std::int64_t step = bap_step(i + 1, bap_intra_.bap_quant);
      if (intra) {
        const int q = ar_.decode_uniform(r.i_max - r.i_min + 1) + r.i_min;
        bap_.value[i] = static_cast<std::int32_t>(q * step);
      } else {
        const int q = decode_symbol(&bap_p_model_[i], true) + r.p_min;
        const std::int64_t v = bap_.value[i] + q * step;
        if (v > kValueLimit || v < -kValueLimit)
          return fail(Errc::kCorrupt, in_.position(),
                      "BAP " + std::to_string(i + 1) + " value runs away (" + std::to_string(v) + ")");
        bap_.value[i] = static_cast<std::int32_t>(v);
      }
    }
  }
  return end_segment("body values");
}

}  // namespace fba::codec
