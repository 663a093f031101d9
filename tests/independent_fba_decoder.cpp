// The independent FBA decoder of the tests (see the header for why it exists
// and how it differs from codec/).
//
// Based on: shared/spec/mpeg4-fba.md §5 (syntax and arithmetic coder),
// Appendix A (BAP tables), §1.1 (QP and default ranges). Every table below is
// retyped from the spec text, not taken from codec/ or fba/.
#include "tests/independent_fba_decoder.h"

#include <cstddef>

namespace fba::test::indep {
namespace {

// ---- tables -----------------------------------------------------------------

// §1.3: first 0-based FAP index of each of the 10 FAP groups, and the end.
constexpr int kFapGroupStart[11] = {0, 2, 18, 30, 38, 42, 47, 50, 60, 64, 68};

// §1.1 QP column, FAP 1..68 (step = QP * fap_quant).
constexpr int kQp[68] = {
    1, 1, 4, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 1, 1, 1, 1, 1, 1, 1,          // 1-20
    1, 1, 128, 128, 128, 128, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 1, 1, 2, 2,  // 21-40
    2, 2, 1, 1, 1, 1, 512, 170, 170, 170, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,  // 41-60
    1, 1, 1, 1, 1, 1, 1, 1};                                             // 61-68

// §1.1 "I max / P max (quantized)" columns as runs of 1-based FAP numbers.
struct RangeRow {
  int first_fap, last_fap, i_max, p_max;
};
constexpr RangeRow kDefaultRanges[] = {
    {3, 3, 1080, 360},   {4, 4, 600, 180},    {5, 5, 1860, 600},   {6, 9, 600, 180},
    {10, 11, 1860, 600}, {12, 14, 600, 180},  {15, 17, 1080, 360}, {18, 18, 420, 180},
    {19, 20, 1080, 600}, {21, 22, 600, 240},  {23, 24, 1200, 420}, {25, 26, 900, 300},
    {27, 28, 600, 180},  {29, 30, 420, 120},  {31, 36, 900, 360},  {37, 40, 900, 300},
    {41, 42, 600, 180},  {43, 47, 1080, 420}, {48, 50, 1860, 600}, {51, 51, 600, 180},
    {52, 52, 1860, 600}, {53, 56, 600, 180},  {57, 58, 1860, 600}, {59, 60, 600, 180},
    {61, 62, 540, 120},  {63, 63, 680, 180},  {64, 64, 900, 180},  {65, 66, 900, 240},
    {67, 68, 900, 300}};

// Appendix A: BAP prediction scale by bap_quant.
constexpr int kPredScale[32] = {0,  1,  2,  3,  5,  7,  9,  11, 14, 17,  20,  23,  27,  31,  35,  39,
                                43, 47, 52, 57, 62, 67, 72, 77, 82, 88, 94, 100, 106, 113, 120, 127};

// Appendix A: BQP for BAP 1..296 (16 per row as in the spec, the last rows all 1).
constexpr int kBqpHead[186] = {
    170, 170, 170, 170, 170, 170, 170, 256, 256, 170, 170, 256, 256, 170, 170, 256,
    256, 256, 256, 256, 256, 256, 256, 170, 170, 170, 170, 170, 170, 170, 170, 170,
    170, 170, 170, 256, 256, 170, 170, 256, 256, 170, 170, 170, 170, 256, 256, 170,
    170, 170, 256, 256, 256, 170, 170, 170, 256, 256, 256, 170, 170, 170, 256, 256,
    256, 256, 256, 256, 256, 256, 256, 170, 170, 170, 256, 256, 256, 256, 256, 256,
    256, 256, 256, 256, 256, 256, 170, 170, 170, 256, 256, 256, 256, 256, 256, 256,
    256, 256, 170, 170, 170, 256, 256, 256, 256, 256, 256, 170, 170, 170, 256, 256,
    256, 170, 170, 170, 256, 256, 256, 170, 170, 170, 512, 512, 170, 170, 170, 170,
    256, 256, 170, 170, 170, 170, 256, 256, 170, 170, 170, 170, 256, 256, 170, 170,
    170, 170, 256, 256, 170, 170, 170, 170, 256, 256, 170, 170, 170, 170, 256, 256,
    170, 170, 170, 170, 256, 256, 170, 170, 170, 170, 170, 170, 170, 170, 256, 256,
    170, 170, 170, 170, 2, 2, 2, 170, 170, 170};
int bqp(int bap_index) { return bap_index < 186 ? kBqpHead[bap_index] : 1; }

// Appendix A: the 24 BAP groups, 1-based BAP numbers in coding order. The last
// five groups are consecutive runs, written as {first, last} pairs below.
const std::vector<std::vector<int>>& bap_groups() {
  static const std::vector<std::vector<int>> groups = [] {
    std::vector<std::vector<int>> g = {
        {1, 2, 3},
        {4, 6, 10, 14},
        {5, 7, 11, 15},
        {8, 12, 16, 18, 20, 22},
        {9, 13, 17, 19, 21, 23},
        {32, 34, 36, 38, 42},
        {33, 35, 37, 39, 43},
        {24, 26, 28, 30, 40, 44, 46},
        {25, 27, 29, 31, 41, 45, 47},
        {48, 49, 50, 60, 61, 62, 87, 88, 89, 114, 115, 116},
        {54, 55, 56, 72, 73, 74, 99, 100, 101, 108, 109, 110, 120, 121, 122},
        {57, 58, 59, 66, 67, 68, 81, 82, 83, 93, 94, 95, 105, 106, 107, 117, 118, 119},
        {63, 64, 65, 69, 70, 71, 75, 76, 77, 90, 91, 92, 102, 103, 104, 111, 112, 113},
        {51, 52, 53, 78, 79, 80, 84, 85, 86, 96, 97, 98},
        {125, 131, 133, 137, 143, 145, 149, 155, 157, 161, 167, 169, 171, 173, 177, 179},
        {126, 132, 134, 138, 144, 146, 150, 156, 158, 162, 168, 170, 172, 174, 178, 180},
        {123, 127, 129, 135, 139, 141, 147, 151, 153, 159, 163, 165, 175},
        {124, 128, 130, 136, 140, 142, 148, 152, 154, 160, 164, 166, 176},
        {181, 182, 183, 184, 185, 186}};
    for (int first = 187; first < 297; first += 22) {
      std::vector<int> run;
      for (int b = first; b < first + 22; ++b) run.push_back(b);
      g.push_back(run);
    }
    for (auto& grp : g)
      for (int& b : grp) b -= 1;  // to 0-based
    return g;
  }();
  return groups;
}

constexpr int kRangeDelta = 60;  // §5.5: unit of the transmitted min/max
constexpr std::int64_t kQ1 = 16384, kQ2 = 32768, kQ3 = 49152, kTop = 65535, kMaxFrequency = 16383;

// ---- bits -------------------------------------------------------------------

struct Stop {
  std::string what;
};

// The stream as one byte per bit (MSB first), and a cursor.
struct Bits {
  std::vector<std::uint8_t> bit;
  std::size_t pos = 0;

  [[noreturn]] void stop(const std::string& what) const {
    throw Stop{"bit " + std::to_string(pos) + ": " + what};
  }
  std::uint32_t take(int n, const char* element) {
    if (pos + static_cast<std::size_t>(n) > bit.size()) stop(std::string("stream ends inside ") + element);
    std::uint32_t v = 0;
    for (int i = 0; i < n; ++i) v = (v << 1) | bit[pos++];
    return v;
  }
  void marker(const char* where) {
    if (take(1, where) != 1) stop(std::string(where) + ": marker bit is 0");
  }
  // §5.2: a whole stuffing byte when aligned, else up to the boundary.
  std::size_t next_boundary() const { return pos % 8 == 0 ? pos + 8 : (pos + 7) / 8 * 8; }
  // §5.2 nextbits_bytealigned(): 32 bits after the next boundary (zeros past the end).
  std::uint32_t peek_aligned() const {
    std::uint32_t v = 0;
    for (std::size_t p = next_boundary(); p < next_boundary() + 32; ++p) v = (v << 1) | (p < bit.size() ? bit[p] : 0);
    return v;
  }
};

// ---- arithmetic decoder (§5.7) ----------------------------------------------

struct Model {
  std::int64_t lo = 0;
  std::vector<std::int64_t> freq;   // per symbol
  std::vector<std::int64_t> cumul;  // cumul[j] = sum of freq[j..], cumul[n] = 0
};

Model make_model(std::int64_t lo, std::int64_t hi, Bits& bits) {
  if (hi < lo) bits.stop("empty symbol range " + std::to_string(lo) + ".." + std::to_string(hi));
  if (hi - lo > 1 << 20) bits.stop("symbol range too large");
  Model m;
  m.lo = lo;
  const std::int64_t n = hi - lo + 1;
  m.freq.assign(static_cast<std::size_t>(n), 1);
  for (std::int64_t j = 0; j <= n; ++j) m.cumul.push_back(n - j);
  return m;
}

void adapt(Model& m, std::size_t s) {
  if (m.cumul[0] == kMaxFrequency) {
    std::int64_t sum = 0;
    for (std::size_t j = m.freq.size(); j-- > 0;) {
      m.freq[j] = (m.freq[j] + 1) / 2;
      sum += m.freq[j];
      m.cumul[j] = sum;
    }
  }
  m.freq[s] += 1;
  for (std::size_t j = 0; j <= s; ++j) m.cumul[j] += 1;
}

struct Arith {
  std::int64_t low = 0, high = kTop, code = 0;
  int zeros = 0;  // consecutive zero bits read (§5.2 start-code emulation)
};

int arith_bit(Bits& bits, Arith& a) {
  int b = static_cast<int>(bits.take(1, "arithmetic-coded data"));
  if (a.zeros == 22) {
    if (b != 1) bits.stop("marker bit stuffing error");
    a.zeros = 0;
    b = static_cast<int>(bits.take(1, "arithmetic-coded data"));
  }
  a.zeros = b ? 0 : a.zeros + 1;
  return b;
}

void arith_begin(Bits& bits, Arith& a) {
  a = Arith{};
  for (int i = 0; i < 16; ++i) a.code = 2 * a.code + arith_bit(bits, a);
}

// The symbol's value (model index + lo).
std::int64_t arith_symbol(Bits& bits, Arith& a, Model& m, bool adaptive) {
  const std::int64_t length = a.high - a.low + 1;
  const std::int64_t total = m.cumul[0];
  const std::int64_t cum = (-1 + (a.code - a.low + 1) * total) / length;  // C truncation as the spec
  std::size_t k = 1;
  while (k < m.cumul.size() && m.cumul[k] > cum) ++k;
  if (k >= m.cumul.size()) bits.stop("arithmetic code value outside the model");
  a.high = a.low - 1 + (length * m.cumul[k - 1]) / total;
  a.low += (length * m.cumul[k]) / total;
  for (;;) {
    std::int64_t shift = 0;
    if (a.high < kQ2) {
      shift = 0;
    } else if (a.low >= kQ2) {
      shift = kQ2;
    } else if (a.low >= kQ1 && a.high < kQ3) {
      shift = kQ1;
    } else {
      break;
    }
    a.low = 2 * (a.low - shift);
    a.high = 2 * (a.high - shift) + 1;
    a.code = 2 * (a.code - shift) + arith_bit(bits, a);
  }
  if (adaptive) adapt(m, k - 1);
  return static_cast<std::int64_t>(k - 1) + m.lo;
}

// §5.7 adjust_bits(): the 16-bit look-ahead less the 2 flush bits goes back.
void arith_end(Bits& bits) {
  if (bits.pos < 14) bits.stop("segment shorter than its look-ahead");
  bits.pos -= 14;
}

std::int64_t dequant(std::int64_t q, std::int64_t step) { return step == 0 ? q : q * step; }

// ---- decoder state ----------------------------------------------------------

struct FaceState {
  bool have_intra = false;
  int quant = 0;
  std::array<bool, 68> mask{};
  std::array<std::int64_t, 68> i_min{}, i_max{}, p_min{}, p_max{};
  std::array<std::int64_t, 68> value{};
  std::array<std::int64_t, 7> ve{};  // viseme 1, 2, blend, expression 1, intensity 1, 2, intensity 2
  int viseme_def = 0, init_face = 0, expression_def = 0;
  std::vector<Model> intra_models, inter_models;  // [0..6] ve, [7 + i] FAP index i
};

struct BodyState {
  bool have_intra = false;
  int quant = 0;
  std::array<bool, 296> mask{};
  std::array<std::int64_t, 296> i_min{}, i_max{}, p_min{}, p_max{};
  std::array<std::int64_t, 296> value{};
  std::vector<Model> intra_models, inter_models;  // by 0-based BAP number
};

// §5.3 frame-rate / time-code (intra) and skip-frames block.
void timing_block(Bits& bits, bool intra, IndependentPlane& p) {
  if (intra) {
    if (bits.take(1, "is_frame_rate")) {
      const double rate = bits.take(8, "frame_rate");
      const double seconds = bits.take(4, "seconds");
      const bool offset = bits.take(1, "frequency_offset") != 0;
      p.rate_signalled = true;
      p.frame_rate = (rate + seconds / 16.0) * (offset ? 1000.0 / 1001.0 : 1.0);
    }
    if (bits.take(1, "is_time_code")) {
      p.time_code = true;
      bits.take(5, "time_code_hours");
      bits.take(6, "time_code_minutes");
      bits.marker("time_code");
      bits.take(6, "time_code_seconds");
    }
  }
  if (bits.take(1, "skip_frames")) {
    std::uint32_t piece = 0;
    do {
      piece = bits.take(4, "number_of_frames_to_skip");
      p.skip += piece;
    } while (piece == 15);
  }
}

// The four new-min/max flags and their values, for FAP or BAP tables. `groups`
// lists the element indices per group (the marker counter restarts per group).
template <std::size_t N>
void new_minmax(Bits& bits, const std::vector<std::vector<int>>& groups, const std::array<bool, N>& mask,
                std::int64_t scale, bool check_markers, std::array<std::int64_t, N>& i_min,
                std::array<std::int64_t, N>& i_max, std::array<std::int64_t, N>& p_min,
                std::array<std::int64_t, N>& p_max) {
  bool flag[4];
  for (bool& f : flag) f = bits.take(1, "is_new_minmax") != 0;
  std::array<std::int64_t, N>* tables[4] = {&i_max, &i_min, &p_max, &p_min};
  for (int t = 0; t < 4; ++t) {
    if (!flag[t]) continue;
    for (const auto& grp : groups) {
      for (std::size_t j = 0; j < grp.size(); ++j) {
        if (j % 4 == 0) {
          const std::uint32_t m = bits.take(1, "min/max marker");
          if (check_markers && m != 1) bits.stop("min/max marker bit is 0");
        }
        const int e = grp[j];
        if (!mask[static_cast<std::size_t>(e)]) continue;
        const std::int64_t v = static_cast<std::int64_t>(bits.take(5, "min/max value")) * kRangeDelta / scale;
        (*tables[t])[static_cast<std::size_t>(e)] = (t % 2 == 0) ? v : -v;
      }
    }
  }
}

// FAP groups for the min/max loop: FAP indices 2..67 cut at the group starts.
const std::vector<std::vector<int>>& fap_minmax_groups() {
  static const std::vector<std::vector<int>> groups = [] {
    std::vector<std::vector<int>> g;
    for (int k = 1; k < 10; ++k) {
      std::vector<int> run;
      for (int i = kFapGroupStart[k]; i < kFapGroupStart[k + 1]; ++i) run.push_back(i);
      g.push_back(run);
    }
    return g;
  }();
  return groups;
}

void face_intra_header(Bits& bits, FaceState& f) {
  f.quant = static_cast<int>(bits.take(5, "fap_quant"));
  for (int g = 0; g < 10; ++g) {
    bits.marker("FAP group");
    const std::uint32_t type = bits.take(2, "fap_mask_type");
    for (int i = kFapGroupStart[g]; i < kFapGroupStart[g + 1]; ++i)
      f.mask[static_cast<std::size_t>(i)] = (type == 1 || type == 2) ? bits.take(1, "fap_group_mask") != 0 : type == 3;
  }
  bits.take(1, "fba_suggested_gender");
  if (bits.take(1, "coding_type")) bits.stop("DCT segment coding (coding_type 1) is not decoded");
  const std::int64_t scale = f.quant ? f.quant : 1;
  if (f.i_min[3] == 0 && f.i_max[3] == 0) {  // §5.5: defaults, once (visage's guard)
    for (const RangeRow& r : kDefaultRanges) {
      for (int n = r.first_fap; n <= r.last_fap; ++n) {
        const std::int64_t imax = (r.i_max + kRangeDelta - 1) / kRangeDelta * kRangeDelta;
        const std::int64_t pmax = (r.p_max + kRangeDelta - 1) / kRangeDelta * kRangeDelta;
        const auto i = static_cast<std::size_t>(n - 1);
        f.i_max[i] = imax / scale;
        f.i_min[i] = -(imax / scale);
        f.p_max[i] = pmax / scale;
        f.p_min[i] = -(pmax / scale);
      }
    }
  }
  new_minmax(bits, fap_minmax_groups(), f.mask, scale, false, f.i_min, f.i_max, f.p_min, f.p_max);
  const std::int64_t blend_max = f.quant ? (63 + f.quant / 2) / f.quant : 63;
  const std::int64_t ve_max[7] = {14, 14, blend_max, 6, blend_max, 6, blend_max};
  f.intra_models.clear();
  f.inter_models.clear();
  for (std::int64_t m : ve_max) {
    f.intra_models.push_back(make_model(0, m, bits));
    f.inter_models.push_back(make_model(-m, m, bits));
  }
  for (std::size_t i = 0; i < 68; ++i) {
    const bool use = i >= 2 && f.mask[i];
    f.intra_models.push_back(use ? make_model(f.i_min[i], f.i_max[i], bits) : Model{});
    f.inter_models.push_back(use ? make_model(f.p_min[i], f.p_max[i], bits) : Model{});
  }
  f.have_intra = true;
}

void face_data(Bits& bits, bool intra, FaceState& f, IndependentPlane& p) {
  if (intra) face_intra_header(bits, f);
  if (!f.have_intra) bits.stop("FAP P plane before any FAP intra plane");
  std::vector<Model>& models = intra ? f.intra_models : f.inter_models;
  Arith a;
  auto ve_segment = [&](int first, int last) {
    arith_begin(bits, a);
    for (int k = first; k <= last; ++k) {
      std::int64_t v = arith_symbol(bits, a, models[static_cast<std::size_t>(k)], !intra);
      if (k == 2 || k == 4 || k == 6) v = dequant(v, f.quant);  // blend / intensities
      f.ve[static_cast<std::size_t>(k)] = intra ? v : f.ve[static_cast<std::size_t>(k)] + v;
    }
    arith_end(bits);
  };
  if (f.mask[0]) {
    ve_segment(0, 2);
    f.viseme_def = static_cast<int>(bits.take(1, "viseme_def"));
  }
  if (f.mask[1]) {
    ve_segment(3, 6);
    f.init_face = static_cast<int>(bits.take(1, "init_face"));
    f.expression_def = static_cast<int>(bits.take(1, "expression_def"));
  }
  arith_begin(bits, a);
  for (std::size_t i = 2; i < 68; ++i) {
    if (!f.mask[i]) continue;
    const std::int64_t q = arith_symbol(bits, a, models[7 + i], !intra);
    const std::int64_t d = dequant(q, static_cast<std::int64_t>(kQp[i]) * f.quant);
    f.value[i] = intra ? d : f.value[i] + d;
  }
  arith_end(bits);
  p.fap_mask = f.mask;
  for (std::size_t i = 2; i < 68; ++i) p.fap_value[i] = f.mask[i] ? f.value[i] : 0;
  p.viseme = {f.ve[0], f.ve[1], f.ve[2], f.viseme_def};
  p.expression = {f.ve[3], f.ve[4], f.ve[5], f.ve[6], f.init_face, f.expression_def};
}

void body_intra_header(Bits& bits, BodyState& b) {
  b.quant = static_cast<int>(bits.take(5, "bap_quant"));
  const auto& groups = bap_groups();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    bits.marker("BAP group");
    const std::uint32_t type = bits.take(2, "bap_mask_type");
    if (type == 2) bits.stop("bap_mask_type 2 in group " + std::to_string(g + 1));
    for (int i : groups[g]) b.mask[static_cast<std::size_t>(i)] = type == 1 ? bits.take(1, "bap_group_mask") != 0 : type == 3;
  }
  bits.take(1, "fba_suggested_gender");
  if (bits.take(1, "coding_type")) bits.stop("DCT segment coding (coding_type 1) is not decoded");
  const std::int64_t scale = b.quant ? kPredScale[b.quant] : 1;
  new_minmax(bits, groups, b.mask, scale, true, b.i_min, b.i_max, b.p_min, b.p_max);
  b.intra_models.assign(296, Model{});
  b.inter_models.assign(296, Model{});
  for (std::size_t i = 0; i < 296; ++i) {
    if (!b.mask[i]) continue;
    b.intra_models[i] = make_model(b.i_min[i], b.i_max[i], bits);
    b.inter_models[i] = make_model(b.p_min[i], b.p_max[i], bits);
  }
  b.have_intra = true;
}

void body_data(Bits& bits, bool intra, BodyState& b, IndependentPlane& p) {
  if (intra) body_intra_header(bits, b);
  if (!b.have_intra) bits.stop("BAP P plane before any BAP intra plane");
  std::vector<Model>& models = intra ? b.intra_models : b.inter_models;
  Arith a;
  arith_begin(bits, a);
  for (const auto& grp : bap_groups()) {
    for (int e : grp) {
      const auto i = static_cast<std::size_t>(e);
      if (!b.mask[i]) continue;
      const std::int64_t q = arith_symbol(bits, a, models[i], !intra);
      const std::int64_t d = dequant(q, static_cast<std::int64_t>(bqp(e)) * kPredScale[b.quant]);
      b.value[i] = intra ? d : b.value[i] + d;
    }
  }
  arith_end(bits);
  p.bap_mask = b.mask;
  for (std::size_t i = 0; i < 296; ++i) p.bap_value[i] = b.mask[i] ? b.value[i] : 0;
}

}  // namespace

IndependentDecode decode_independently(const std::vector<std::uint8_t>& bytes) {
  IndependentDecode out;
  Bits bits;
  bits.bit.reserve(bytes.size() * 8);
  for (std::uint8_t byte : bytes)
    for (int k = 7; k >= 0; --k) bits.bit.push_back(static_cast<std::uint8_t>((byte >> k) & 1));
  FaceState face;
  BodyState body;
  try {
    out.start_code = bits.take(32, "fba_object_start_code");
    if (out.start_code != 0x1BA && out.start_code != 0x101) {
      bits.pos = 0;
      bits.stop("not an fba_object_start_code");
    }
    for (;;) {
      if (bits.pos >= bits.bit.size()) bits.stop("no end code 0x000001B1");
      const std::uint32_t next = bits.peek_aligned();
      if (next == 0x1B1) break;
      if (next == 0x1BB || next == 0x103) {  // optional plane start code
        bits.pos = bits.next_boundary();
        bits.take(32, "fba_object_plane_start_code");
      }
      IndependentPlane p;
      p.intra = bits.take(1, "is_intra") != 0;
      p.object_mask = static_cast<int>(bits.take(2, "fba_object_mask"));
      if ((p.object_mask & 1) || p.object_mask == 2) timing_block(bits, p.intra, p);
      if (p.object_mask & 1) face_data(bits, p.intra, face, p);
      if (p.object_mask & 2) body_data(bits, p.intra, body, p);
      out.planes.push_back(p);
    }
  } catch (const Stop& s) {
    out.error = s.what;
  }
  return out;
}

}  // namespace fba::test::indep
