#include "fba/standard/fap_state.h"

namespace fba {
namespace {

// Based on: shared/spec/mpeg4-fba.md §1.2, Xface FAPFile::adjustFAPs() as quoted
// there: 8 inner/outer pairs copied both ways, corner raises inner -> outer only.
constexpr std::array<FapCopyPair, 18> kLipPairs = {{
    {4, 51}, {51, 4}, {5, 52}, {52, 5}, {6, 53}, {53, 6}, {7, 54}, {54, 7},
    {8, 55}, {55, 8}, {9, 56}, {56, 9}, {10, 57}, {57, 10}, {11, 58}, {58, 11},
    {12, 59}, {13, 60},
}};

}  // namespace

const std::array<FapCopyPair, 18>& inner_outer_lip_pairs() { return kLipPairs; }

void FapState::reset() {
  value_.fill(0);
  known_.fill(false);
  viseme_ = Viseme{};
  expression_ = Expression{};
}

void FapState::apply(const FapFrame& frame) {
  // `present` grows as copies fill FAPs: a copy only ever goes from a FAP the
  // frame carried (or one filled from it) to one it did not carry.
  std::array<bool, kNumFaps> present = frame.mask;
  if (frame.mask[0]) viseme_ = frame.viseme;
  if (frame.mask[1]) expression_ = frame.expression;
  for (int i = 2; i < kNumFaps; ++i) {
    if (!frame.mask[i]) continue;
    value_[i] = frame.value[i];
    known_[i] = true;
  }

  const auto copy = [&](int from, int to) {
    if (present[from - 1] && !present[to - 1]) {
      value_[to - 1] = value_[from - 1];
      known_[to - 1] = true;
      present[to - 1] = true;
    }
  };
  // The snapshot of `present` before a pass matters: within one pass a FAP
  // filled by a copy must not be copied back to the twin it came from, which
  // cannot happen because its twin is present by then.
  const auto left_right = [&]() {
    for (int n = 3; n <= kNumFaps; ++n) {
      const int twin = fap_info(n).twin;
      if (twin != 0) copy(n, twin);
    }
  };
  if (options_.interpolate_left_right) left_right();
  if (options_.copy_inner_outer_lips) {
    for (const FapCopyPair& p : kLipPairs) copy(p.from, p.to);
    if (options_.interpolate_left_right) left_right();
  }
}

void FapState::fill(FapValues* out) const {
  out->value[0] = 0.0;
  out->value[1] = 0.0;
  for (int i = 2; i < kNumFaps; ++i) out->value[i] = static_cast<double>(value_[i]);
  out->viseme = viseme_;
  out->expression = expression_;
}

}  // namespace fba
