// Based on: shared/spec/mpeg4-fba.md §5.3-5.7, Appendix A (syntax; the mirror
// of codec/fba_decoder.cpp), §5.6 (closed-loop quantiser of the reference
// encoder, visage FBAEncoder.cpp code_ifap()/code_pfap()/quant()).
#include "codec/fba_encoder.h"

#include <cmath>
#include <cstdlib>
#include <memory>

#include "codec/fba_decoder.h"
#include "fba/standard/bap_table.h"
#include "fba/standard/fap_table.h"

namespace fba::codec {
namespace {

constexpr int kMaskIndex[kNumFapGroups + 1] = {0, 2, 18, 30, 38, 42, 47, 50, 60, 64, 68};

std::string frame_prefix(std::int64_t frame) { return "frame " + std::to_string(frame) + ": "; }

}  // namespace

std::int64_t fba_quantize(std::int64_t x, std::int64_t q) {
  if (q == 0) return x;
  const std::int64_t a = x < 0 ? -x : x;
  const std::int64_t m = a <= q / 2 ? 0 : (a + q / 2) / q;
  return x < 0 ? -m : m;
}

Status frame_rate_fields(double fps, FbaObjectPlaneHeader* h) {
  if (!(fps > 0) || fps > 255 + 15.0 / 16)
    return Status::error(Errc::kOutOfRange, "frame rate " + std::to_string(fps) +
                                                " cannot be signalled (0 < rate <= 255.9375)");
  double best_err = 1e300;
  for (int off = 0; off < 2; ++off) {
    const double base = off ? fps * 1001.0 / 1000.0 : fps;
    int fr = static_cast<int>(std::floor(base));
    int sec = static_cast<int>(std::lround((base - fr) * 16));
    if (sec == 16) {
      ++fr;
      sec = 0;
    }
    if (fr > 255 || (fr == 0 && sec == 0)) continue;
    double r = fr + sec / 16.0;
    if (off) r = r * 1000.0 / 1001.0;
    const double err = std::fabs(r - fps);
    if (err < best_err - 1e-12) {
      best_err = err;
      h->frame_rate = fr;
      h->seconds = sec;
      h->frequency_offset = off != 0;
    }
  }
  h->is_frame_rate = true;
  return Status::success();
}

// ---------------------------------------------------------------------------
// FbaPlaneWriter

void FbaPlaneWriter::begin(std::uint32_t object_start_code) {
  out_->write(object_start_code, 32);
  ranges_.reset();
  have_fap_intra_ = have_bap_intra_ = false;
  fap_ = FapFrame{};
  bap_ = BapFrame{};
}

void FbaPlaneWriter::end() {
  out_->stuff_to_byte();
  out_->write(kFbaObjectEndCode, 32);
}

Status FbaPlaneWriter::write_header(const FbaObjectPlaneHeader& h) {
  if (h.fba_object_mask < 1 || h.fba_object_mask > 3)
    return Status::error(Errc::kInvalidArgument, "fba_object_mask must be 1, 2 or 3");
  if (h.plane_start_code) {
    out_->stuff_to_byte();
    out_->write(h.plane_start_code, 32);
  }
  out_->write_bit(h.is_intra);
  out_->write(static_cast<std::uint32_t>(h.fba_object_mask), 2);
  if (h.is_intra) {
    out_->write_bit(h.is_frame_rate);
    if (h.is_frame_rate) {
      out_->write(static_cast<std::uint32_t>(h.frame_rate), 8);
      out_->write(static_cast<std::uint32_t>(h.seconds), 4);
      out_->write_bit(h.frequency_offset);
    }
    out_->write_bit(h.is_time_code);
    if (h.is_time_code) {
      out_->write(static_cast<std::uint32_t>(h.time_code_hours), 5);
      out_->write(static_cast<std::uint32_t>(h.time_code_minutes), 6);
      out_->write_bit(1);  // marker_bit
      out_->write(static_cast<std::uint32_t>(h.time_code_seconds), 6);
    }
  }
  const bool skip = h.skip_frames || h.number_of_frames_to_skip > 0;
  out_->write_bit(skip);
  if (skip) {
    std::int64_t rest = h.number_of_frames_to_skip;
    while (rest >= 15) {
      out_->write(15, 4);
      rest -= 15;
    }
    out_->write(static_cast<std::uint32_t>(rest), 4);
  }
  return Status::success();
}

template <int N>
static void write_minmax(BitWriter* out, const NewMinMax<N>& m, const std::array<bool, N>& mask,
                         const std::function<void(const std::function<void(int, int)>&)>& order) {
  const bool flags[4] = {m.is_i_new_max, m.is_i_new_min, m.is_p_new_max, m.is_p_new_min};
  const std::array<std::uint8_t, N>* codes[4] = {&m.i_new_max, &m.i_new_min, &m.p_new_max, &m.p_new_min};
  for (int k = 0; k < 4; ++k) {
    if (!flags[k]) continue;
    order([&](int index0, int j) {
      if ((j & 3) == 0) out->write_bit(1);  // marker_bit
      if (mask[index0]) out->write((*codes[k])[index0] & 31u, 5);
    });
  }
}

void FbaPlaneWriter::write_fap_intra(const FapIntraSyntax& f) {
  out_->write(static_cast<std::uint32_t>(f.fap_quant), 5);
  for (int g = 0; g < kNumFapGroups; ++g) {
    out_->write_bit(1);  // marker_bit
    out_->write(f.fap_mask_type[g], 2);
    if (f.fap_mask_type[g] == kMaskExplicit || f.fap_mask_type[g] == kMaskInterpolate)
      for (int i = kMaskIndex[g]; i < kMaskIndex[g + 1]; ++i) out_->write_bit(f.fap_mask[i]);
  }
  out_->write_bit(f.fba_suggested_gender);
  out_->write_bit(0);  // coding_type: predictive
  out_->write_bit(f.minmax.is_i_new_max);
  out_->write_bit(f.minmax.is_i_new_min);
  out_->write_bit(f.minmax.is_p_new_max);
  out_->write_bit(f.minmax.is_p_new_min);
  write_minmax<kNumFaps>(out_, f.minmax, f.fap_mask, [](const std::function<void(int, int)>& each) {
    for (int g = 1; g < kNumFapGroups; ++g)
      for (int i = kMaskIndex[g], j = 0; i < kMaskIndex[g + 1]; ++i, ++j) each(i, j);
  });
}

void FbaPlaneWriter::write_bap_intra(const BapIntraSyntax& b) {
  out_->write(static_cast<std::uint32_t>(b.bap_quant), 5);
  for (int g = 1; g <= kNumBapGroups; ++g) {
    out_->write_bit(1);  // marker_bit
    out_->write(b.bap_mask_type[g - 1], 2);
    if (b.bap_mask_type[g - 1] == kMaskExplicit) {
      const BapGroup grp = bap_group(g);
      for (int j = 0; j < grp.size; ++j) out_->write_bit(b.bap_mask[grp.baps[j] - 1]);
    }
  }
  out_->write_bit(b.fba_suggested_gender);
  out_->write_bit(0);  // coding_type
  out_->write_bit(b.minmax.is_i_new_max);
  out_->write_bit(b.minmax.is_i_new_min);
  out_->write_bit(b.minmax.is_p_new_max);
  out_->write_bit(b.minmax.is_p_new_min);
  write_minmax<kNumBaps>(out_, b.minmax, b.bap_mask, [](const std::function<void(int, int)>& each) {
    for (int g = 1; g <= kNumBapGroups; ++g) {
      const BapGroup grp = bap_group(g);
      for (int j = 0; j < grp.size; ++j) each(grp.baps[j] - 1, j);
    }
  });
}

Status FbaPlaneWriter::code_value(bool intra, std::int64_t x, std::int64_t step, const ParamRange& r,
                                  ArithModel* p_model, std::int32_t* rec, const char* what, int number,
                                  std::int64_t frame) {
  const std::int64_t q = fba_quantize(intra ? x : x - *rec, step);
  const std::int32_t lo = intra ? r.i_min : r.p_min, hi = intra ? r.i_max : r.p_max;
  if (q < lo || q > hi)
    return Status::error(Errc::kOutOfRange,
                         frame_prefix(frame) + what + " " + std::to_string(number) + ": value " +
                             std::to_string(x) + " needs " + (intra ? "intra" : "inter") + " symbol " +
                             std::to_string(q) + " outside the range [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]");
  if (intra) {
    ar_.encode_uniform(static_cast<int>(q - lo), hi - lo + 1, out_);
    *rec = static_cast<std::int32_t>(q * step);
  } else {
    ar_.encode(static_cast<int>(q - lo), *p_model, out_);
    p_model->update(static_cast<int>(q - lo));
    *rec = static_cast<std::int32_t>(*rec + q * step);
  }
  return Status::success();
}

Status FbaPlaneWriter::write_fap_values(bool intra, const FapFrame& in, std::int64_t frame) {
  const int fq = fap_intra_.fap_quant;
  if (fap_intra_.fap_mask[0]) {
    ar_.reset();
    const int x[3] = {in.viseme.viseme_select1, in.viseme.viseme_select2, in.viseme.viseme_blend};
    int* rec[3] = {&fap_.viseme.viseme_select1, &fap_.viseme.viseme_select2, &fap_.viseme.viseme_blend};
    for (int k = 0; k < 3; ++k) {
      std::int32_t r = *rec[k];
      Status s = code_value(intra, x[k], ve_step(k, fq), ranges_.ve(k), &ve_p_model_[k], &r,
                            "FAP 1 field", k + 1, frame);
      if (!s) return s;
      *rec[k] = r;
    }
    ar_.flush(out_);
    fap_.viseme.viseme_def = in.viseme.viseme_def & 1;
    out_->write_bit(static_cast<std::uint32_t>(fap_.viseme.viseme_def));
  }
  if (fap_intra_.fap_mask[1]) {
    ar_.reset();
    const Expression& e = in.expression;
    const int x[4] = {e.expression_select1, e.expression_intensity1, e.expression_select2,
                      e.expression_intensity2};
    Expression& o = fap_.expression;
    int* rec[4] = {&o.expression_select1, &o.expression_intensity1, &o.expression_select2,
                   &o.expression_intensity2};
    for (int k = 0; k < 4; ++k) {
      std::int32_t r = *rec[k];
      Status s = code_value(intra, x[k], ve_step(kExpr1 + k, fq), ranges_.ve(kExpr1 + k),
                            &ve_p_model_[kExpr1 + k], &r, "FAP 2 field", k + 1, frame);
      if (!s) return s;
      *rec[k] = r;
    }
    ar_.flush(out_);
    o.init_face = e.init_face & 1;
    o.expression_def = e.expression_def & 1;
    out_->write_bit(static_cast<std::uint32_t>(o.init_face));
    out_->write_bit(static_cast<std::uint32_t>(o.expression_def));
  }
  ar_.reset();
  for (int i = 2; i < kNumFaps; ++i) {
    if (!fap_intra_.fap_mask[i]) continue;
    Status s = code_value(intra, in.value[i], fap_step(i + 1, fq), ranges_.fap(i), &fap_p_model_[i],
                          &fap_.value[i], "FAP", i + 1, frame);
    if (!s) return s;
  }
  ar_.flush(out_);
  return Status::success();
}

Status FbaPlaneWriter::write_bap_values(bool intra, const BapFrame& in, std::int64_t frame) {
  ar_.reset();
  for (int g = 1; g <= kNumBapGroups; ++g) {
    const BapGroup grp = bap_group(g);
    for (int j = 0; j < grp.size; ++j) {
      const int i = grp.baps[j] - 1;
      if (!bap_intra_.bap_mask[i]) continue;
      Status s = code_value(intra, in.value[i], bap_step(i + 1, bap_intra_.bap_quant), ranges_.bap(i),
                            &bap_p_model_[i], &bap_.value[i], "BAP", i + 1, frame);
      if (!s) return s;
    }
  }
  ar_.flush(out_);
  return Status::success();
}

Status FbaPlaneWriter::write_plane(const FbaPlaneSyntax& syntax, const StreamFrame& frame) {
  const FbaObjectPlaneHeader& h = syntax.header;
  const bool face = (h.fba_object_mask & kFapParamSetMask) != 0;
  const bool body = (h.fba_object_mask & kBapParamSetMask) != 0;
  const std::int64_t fn = frame.frame_number;
  if (face != frame.has_fap || body != frame.has_bap)
    return Status::error(Errc::kInvalidArgument,
                         frame_prefix(fn) + "face/body parts differ from the plane's fba_object_mask");
  if (face && !h.is_intra && !have_fap_intra_)
    return Status::error(Errc::kInvalidArgument, frame_prefix(fn) + "predictive face plane before an intra one");
  if (body && !h.is_intra && !have_bap_intra_)
    return Status::error(Errc::kInvalidArgument, frame_prefix(fn) + "predictive body plane before an intra one");
  if (face && h.is_intra && syntax.fap.coding_type != 0)
    return Status::error(Errc::kUnsupported, frame_prefix(fn) + "coding_type 1 (DCT) cannot be encoded");
  Status s = write_header(h);
  if (!s) return s;
  fap_.frame_number = fn;
  bap_.frame_number = fn;
  if (face) {
    if (h.is_intra) {
      fap_intra_ = syntax.fap;
      have_fap_intra_ = true;
      write_fap_intra(fap_intra_);
      ranges_.apply_fap_intra(fap_intra_);
      for (int i = 2; i < kNumFaps; ++i)
        if (fap_intra_.fap_mask[i]) fap_p_model_[i].init(ranges_.fap(i).p_max - ranges_.fap(i).p_min + 1);
      for (int k = 0; k < kNumVe; ++k) ve_p_model_[k].init(ranges_.ve(k).p_max - ranges_.ve(k).p_min + 1);
      fap_.mask = fap_intra_.fap_mask;
    }
    if (frame.fap.mask != fap_intra_.fap_mask)
      return Status::error(Errc::kInvalidArgument,
                           frame_prefix(fn) + "FAP mask differs from the mask of its intra plane");
    s = write_fap_values(h.is_intra, frame.fap, fn);
    if (!s) return s;
  }
  if (body) {
    if (h.is_intra) {
      bap_intra_ = syntax.bap;
      have_bap_intra_ = true;
      write_bap_intra(bap_intra_);
      s = ranges_.apply_bap_intra(bap_intra_);
      if (!s) return Status::error(s.code, frame_prefix(fn) + s.message);
      for (int i = 0; i < kNumBaps; ++i)
        if (bap_intra_.bap_mask[i]) bap_p_model_[i].init(ranges_.bap(i).p_max - ranges_.bap(i).p_min + 1);
      bap_.mask = bap_intra_.bap_mask;
    }
    if (frame.bap.mask != bap_intra_.bap_mask)
      return Status::error(Errc::kInvalidArgument,
                           frame_prefix(fn) + "BAP mask differs from the mask of its intra plane");
    s = write_bap_values(h.is_intra, frame.bap, fn);
    if (!s) return s;
  }
  return Status::success();
}

// ---------------------------------------------------------------------------
// encode_fba: planning pass + writing pass.

namespace {

// Needed range magnitudes of one group of planes (an intra plane and its P planes).
struct GopPlan {
  std::int64_t first_plane = 0;
  bool face = false, body = false;
  std::array<bool, kNumFaps> fap_mask{};
  std::array<bool, kNumBaps> bap_mask{};
  std::array<std::int32_t, kNumFaps> fi_max{}, fi_min{}, fp_max{}, fp_min{};
  std::array<std::int32_t, kNumBaps> bi_max{}, bi_min{}, bp_max{}, bp_min{};
};

void need(std::int64_t q, std::int32_t* max_need, std::int32_t* min_need) {
  if (q > *max_need) *max_need = static_cast<std::int32_t>(q);
  if (-q > *min_need) *min_need = static_cast<std::int32_t>(-q);
}

class Planner {
 public:
  explicit Planner(const FbaEncoderOptions& o) : opt_(o) {}

  Status add(const StreamFrame& f) {
    const bool layout_changed =
        gops_.empty() || f.has_fap != cur().face || f.has_bap != cur().body ||
        (f.has_fap && f.fap.mask != cur().fap_mask) || (f.has_bap && f.bap.mask != cur().bap_mask);
    bool intra = layout_changed || (opt_.intra_every > 0 && since_intra_ >= opt_.intra_every);
    if (!intra && !try_inter(f)) intra = true;
    if (intra) {
      Status s = start_gop(f);
      if (!s) return s;
    }
    ++planes_;
    ++since_intra_;
    return Status::success();
  }
  std::vector<GopPlan>& gops() { return gops_; }

 private:
  GopPlan& cur() { return gops_.back(); }

  // P symbols of this frame; false if one does not fit any P range.
  bool try_inter(const StreamFrame& f) {
    const int fq = opt_.fap_quant;
    const std::int32_t fmax = max_codable_range(fq);
    const std::int32_t bmax = max_codable_range(bap_pred_scale(opt_.bap_quant));
    // Pass A: check.
    if (f.has_fap) {
      const int vx[kNumVe] = {f.fap.viseme.viseme_select1, f.fap.viseme.viseme_select2, f.fap.viseme.viseme_blend,
                              f.fap.expression.expression_select1, f.fap.expression.expression_intensity1,
                              f.fap.expression.expression_select2, f.fap.expression.expression_intensity2};
      for (int k = 0; k < kNumVe; ++k) {
        if (!cur().fap_mask[k < 3 ? 0 : 1]) continue;
        const std::int64_t q = fba_quantize(vx[k] - ve_rec_[k], ve_step(k, fq));
        if (q > ve_range_.ve(k).p_max || q < ve_range_.ve(k).p_min) return false;
      }
      for (int i = 2; i < kNumFaps; ++i) {
        if (!cur().fap_mask[i]) continue;
        const std::int64_t q = fba_quantize(f.fap.value[i] - fap_rec_[i], fap_step(i + 1, fq));
        if (q > fmax || -q > fmax) return false;
      }
    }
    if (f.has_bap) {
      for (int i = 0; i < kNumBaps; ++i) {
        if (!cur().bap_mask[i]) continue;
        const std::int64_t q = fba_quantize(f.bap.value[i] - bap_rec_[i], bap_step(i + 1, opt_.bap_quant));
        if (q > bmax || -q > bmax) return false;
      }
    }
    // Pass B: commit.
    if (f.has_fap) {
      const int vx[kNumVe] = {f.fap.viseme.viseme_select1, f.fap.viseme.viseme_select2, f.fap.viseme.viseme_blend,
                              f.fap.expression.expression_select1, f.fap.expression.expression_intensity1,
                              f.fap.expression.expression_select2, f.fap.expression.expression_intensity2};
      for (int k = 0; k < kNumVe; ++k) {
        const std::int64_t st = ve_step(k, fq);
        ve_rec_[k] += static_cast<std::int32_t>(fba_quantize(vx[k] - ve_rec_[k], st) * st);
      }
      for (int i = 2; i < kNumFaps; ++i) {
        if (!cur().fap_mask[i]) continue;
        const std::int64_t st = fap_step(i + 1, fq);
        const std::int64_t q = fba_quantize(f.fap.value[i] - fap_rec_[i], st);
        need(q, &cur().fp_max[i], &cur().fp_min[i]);
        fap_rec_[i] += static_cast<std::int32_t>(q * st);
      }
    }
    if (f.has_bap) {
      for (int i = 0; i < kNumBaps; ++i) {
        if (!cur().bap_mask[i]) continue;
        const std::int64_t st = bap_step(i + 1, opt_.bap_quant);
        const std::int64_t q = fba_quantize(f.bap.value[i] - bap_rec_[i], st);
        need(q, &cur().bp_max[i], &cur().bp_min[i]);
        bap_rec_[i] += static_cast<std::int32_t>(q * st);
      }
    }
    return true;
  }

  Status start_gop(const StreamFrame& f) {
    GopPlan g;
    g.first_plane = planes_;
    g.face = f.has_fap;
    g.body = f.has_bap;
    if (f.has_fap) g.fap_mask = f.fap.mask;
    if (f.has_bap) g.bap_mask = f.bap.mask;
    const int fq = opt_.fap_quant;
    const std::int32_t fmax = max_codable_range(fq);
    const std::int32_t bmax = max_codable_range(bap_pred_scale(opt_.bap_quant));
    if (f.has_fap) {
      FapIntraSyntax dummy;
      dummy.fap_quant = fq;
      ve_range_.apply_fap_intra(dummy);
      const int vx[kNumVe] = {f.fap.viseme.viseme_select1, f.fap.viseme.viseme_select2, f.fap.viseme.viseme_blend,
                              f.fap.expression.expression_select1, f.fap.expression.expression_intensity1,
                              f.fap.expression.expression_select2, f.fap.expression.expression_intensity2};
      for (int k = 0; k < kNumVe; ++k) {
        const std::int64_t st = ve_step(k, fq);
        const std::int64_t q = fba_quantize(vx[k], st);
        if (g.fap_mask[k < 3 ? 0 : 1] && (q > ve_range_.ve(k).i_max || q < ve_range_.ve(k).i_min))
          return Status::error(Errc::kOutOfRange, frame_prefix(f.frame_number) + "FAP " +
                                                      std::to_string(k < 3 ? 1 : 2) + " field value " +
                                                      std::to_string(vx[k]) + " out of range");
        ve_rec_[k] = static_cast<std::int32_t>(q * st);
      }
      for (int i = 2; i < kNumFaps; ++i) {
        if (!g.fap_mask[i]) continue;
        const std::int64_t st = fap_step(i + 1, fq);
        const std::int64_t q = fba_quantize(f.fap.value[i], st);
        if (q > fmax || -q > fmax)
          return Status::error(Errc::kOutOfRange,
                               frame_prefix(f.frame_number) + "FAP " + std::to_string(i + 1) + " value " +
                                   std::to_string(f.fap.value[i]) + " cannot be coded in an intra plane at fap_quant " +
                                   std::to_string(fq) + " (at most " + std::to_string(fmax * st) +
                                   "); use a larger --quant");
        need(q, &g.fi_max[i], &g.fi_min[i]);
        fap_rec_[i] = static_cast<std::int32_t>(q * st);
      }
    }
    if (f.has_bap) {
      for (int i = 0; i < kNumBaps; ++i) {
        if (!g.bap_mask[i]) continue;
        const std::int64_t st = bap_step(i + 1, opt_.bap_quant);
        const std::int64_t q = fba_quantize(f.bap.value[i], st);
        if (q > bmax || -q > bmax)
          return Status::error(Errc::kOutOfRange,
                               frame_prefix(f.frame_number) + "BAP " + std::to_string(i + 1) + " value " +
                                   std::to_string(f.bap.value[i]) + " cannot be coded in an intra plane at bap_quant " +
                                   std::to_string(opt_.bap_quant) + "; use a larger --bap-quant");
        need(q, &g.bi_max[i], &g.bi_min[i]);
        bap_rec_[i] = static_cast<std::int32_t>(q * st);
      }
    }
    gops_.push_back(g);
    since_intra_ = 0;
    return Status::success();
  }

  FbaEncoderOptions opt_;
  std::vector<GopPlan> gops_;
  std::int64_t planes_ = 0;
  std::int64_t since_intra_ = 0;
  FbaRangeState ve_range_;  // only its viseme/expression ranges are used
  std::array<std::int32_t, kNumVe> ve_rec_{};
  std::array<std::int32_t, kNumFaps> fap_rec_{};
  std::array<std::int32_t, kNumBaps> bap_rec_{};
};

template <int N>
void fill_codes(NewMinMax<N>* m, const std::array<bool, N>& mask, const std::array<std::int32_t, N>& i_max,
                const std::array<std::int32_t, N>& i_min, const std::array<std::int32_t, N>& p_max,
                const std::array<std::int32_t, N>& p_min, int scale) {
  m->is_i_new_max = m->is_i_new_min = m->is_p_new_max = m->is_p_new_min = true;
  for (int i = 0; i < N; ++i) {
    if (!mask[i]) continue;
    // The planner only accepts needs within max_codable_range, so a code exists.
    m->i_new_max[i] = static_cast<std::uint8_t>(range_code_for(i_max[i], scale));
    m->i_new_min[i] = static_cast<std::uint8_t>(range_code_for(i_min[i], scale));
    m->p_new_max[i] = static_cast<std::uint8_t>(range_code_for(p_max[i], scale));
    m->p_new_min[i] = static_cast<std::uint8_t>(range_code_for(p_min[i], scale));
  }
}

std::uint8_t group_mask_type(const bool* mask, int b, int e) {
  int set = 0;
  for (int i = b; i < e; ++i) set += mask[i] ? 1 : 0;
  return set == 0 ? kMaskNone : set == e - b ? kMaskAll : kMaskExplicit;
}

FbaPlaneSyntax intra_syntax(const GopPlan& g, const FbaEncoderOptions& o, const FbaObjectPlaneHeader& rate) {
  FbaPlaneSyntax s;
  s.header = rate;
  s.header.is_intra = true;
  s.header.fba_object_mask = (g.face ? kFapParamSetMask : 0) | (g.body ? kBapParamSetMask : 0);
  if (g.face) {
    FapIntraSyntax& f = s.fap;
    f.fap_quant = o.fap_quant;
    f.fap_mask = g.fap_mask;
    for (int grp = 0; grp < kNumFapGroups; ++grp)
      f.fap_mask_type[grp] = group_mask_type(g.fap_mask.data(), kMaskIndex[grp], kMaskIndex[grp + 1]);
    fill_codes<kNumFaps>(&f.minmax, g.fap_mask, g.fi_max, g.fi_min, g.fp_max, g.fp_min, o.fap_quant);
  }
  if (g.body) {
    BapIntraSyntax& b = s.bap;
    b.bap_quant = o.bap_quant;
    b.bap_mask = g.bap_mask;
    for (int grp = 1; grp <= kNumBapGroups; ++grp) {
      const BapGroup bg = bap_group(grp);
      int set = 0;
      for (int j = 0; j < bg.size; ++j) set += g.bap_mask[bg.baps[j] - 1] ? 1 : 0;
      b.bap_mask_type[grp - 1] = set == 0 ? kMaskNone : set == bg.size ? kMaskAll : kMaskExplicit;
    }
    fill_codes<kNumBaps>(&b.minmax, g.bap_mask, g.bi_max, g.bi_min, g.bp_max, g.bp_min,
                         bap_pred_scale(o.bap_quant));
  }
  return s;
}

// Streams the writer's complete bytes to the sink.
void drain(BitWriter* w, const ByteSink& sink, FbaEncodeStats* stats) {
  if (w->bytes().empty()) return;
  sink(w->bytes().data(), w->bytes().size());
  if (stats) stats->bytes += static_cast<std::int64_t>(w->bytes().size());
  w->clear_bytes();
}

Status check_frame_number(const StreamFrame& f, std::int64_t previous, std::int64_t* skip) {
  if (f.frame_number < 0)
    return Status::error(Errc::kInvalidArgument, frame_prefix(f.frame_number) + "negative frame number");
  if (previous >= 0 && f.frame_number <= previous)
    return Status::error(Errc::kInvalidArgument,
                         frame_prefix(f.frame_number) + "frame number does not increase (previous " +
                             std::to_string(previous) + "): a stream cannot carry it");
  *skip = previous < 0 ? f.frame_number : f.frame_number - previous - 1;
  return Status::success();
}

}  // namespace

Status encode_fba(const FrameReplay& frames, const FbaEncoderOptions& o, const ByteSink& sink,
                  FbaEncodeStats* stats) {
  if (o.fap_quant < 0 || o.fap_quant > 31 || o.bap_quant < 0 || o.bap_quant > 31)
    return Status::error(Errc::kInvalidArgument, "quantiser must be 0..31");
  if (o.intra_every < 0) return Status::error(Errc::kInvalidArgument, "intra period must be >= 0");
  FbaObjectPlaneHeader rate;
  Status s = frame_rate_fields(o.frame_rate, &rate);
  if (!s) return s;

  // Pass 1: plan.
  Planner planner(o);
  std::int64_t previous = -1;
  s = frames([&](const StreamFrame& f) -> Status {
    std::int64_t skip = 0;
    Status c = check_frame_number(f, previous, &skip);
    if (!c) return c;
    previous = f.frame_number;
    if (!f.has_fap && !f.has_bap)
      return Status::error(Errc::kInvalidArgument, frame_prefix(f.frame_number) + "frame has neither FAPs nor BAPs");
    return planner.add(f);
  });
  if (!s) return s;

  // Pass 2: write.
  const std::vector<GopPlan>& gops = planner.gops();
  BitWriter bits;
  FbaPlaneWriter writer(&bits);
  writer.begin();
  FbaEncodeStats local;
  FbaEncodeStats* st = stats ? stats : &local;
  *st = FbaEncodeStats{};
  std::int64_t plane = 0;
  size_t next_gop = 0;
  previous = -1;
  s = frames([&](const StreamFrame& f) -> Status {
    std::int64_t skip = 0;
    Status c = check_frame_number(f, previous, &skip);
    if (!c) return c;
    previous = f.frame_number;
    FbaPlaneSyntax syntax;
    if (next_gop < gops.size() && gops[next_gop].first_plane == plane) {
      syntax = intra_syntax(gops[next_gop], o, rate);
      ++next_gop;
      ++st->intra_planes;
    } else {
      syntax.header.is_intra = false;
      syntax.header.fba_object_mask = (f.has_fap ? kFapParamSetMask : 0) | (f.has_bap ? kBapParamSetMask : 0);
    }
    syntax.header.skip_frames = skip > 0;
    syntax.header.number_of_frames_to_skip = skip;
    c = writer.write_plane(syntax, f);
    if (!c) return c;
    ++plane;
    drain(&bits, sink, st);
    return Status::success();
  });
  if (!s) return s;
  if (plane != planner.gops().back().first_plane && plane == 0)
    return Status::error(Errc::kInvalidArgument, "no frames to encode");
  writer.end();
  drain(&bits, sink, st);
  st->planes = plane;
  return Status::success();
}

Status encode_fba_like(const FrameReplay& frames, const std::string& like_path, const ByteSink& sink,
                       FbaEncodeStats* stats) {
  FbaDecoder original;
  Status s = original.open_file(like_path);
  if (!s) return s;
  BitWriter bits;
  FbaPlaneWriter writer(&bits);
  writer.begin(original.object_start_code());
  FbaEncodeStats local;
  FbaEncodeStats* st = stats ? stats : &local;
  *st = FbaEncodeStats{};
  auto probe = std::make_unique<FbaFrame>();
  s = frames([&](const StreamFrame& f) -> Status {
    if (!original.next_frame(probe.get())) {
      if (!original.status()) return original.status();
      return Status::error(Errc::kInvalidArgument, like_path + ": has fewer planes than the input has frames (" +
                                                       std::to_string(st->planes) + ")");
    }
    if (probe->frame_number != f.frame_number)
      return Status::error(Errc::kInvalidArgument,
                           frame_prefix(f.frame_number) + like_path + " has frame " +
                               std::to_string(probe->frame_number) + " at this position");
    Status c = writer.write_plane(original.plane(), f);
    if (!c) return c;
    if (original.plane().header.is_intra) ++st->intra_planes;
    ++st->planes;
    drain(&bits, sink, st);
    return Status::success();
  });
  if (!s) return s;
  if (original.next_frame(probe.get()))
    return Status::error(Errc::kInvalidArgument, like_path + ": has more planes than the input has frames (" +
                                                     std::to_string(st->planes) + ")");
  if (!original.status()) return original.status();
  writer.end();
  drain(&bits, sink, st);
  return Status::success();
}

}  // namespace fba::codec
