// ArithModel: the adaptive frequency model of the FBA arithmetic coder.
//
// Based on: shared/spec/mpeg4-fba.md §5.7 (visage FBADecoder init_arith(),
// update(); H.263 Annex E syntax-based arithmetic coding).
//
// An alphabet of n symbols (0..n-1). cumul is descending: cumul[j] = sum of
// freq[j..n-1], cumul[n] = 0, so cumul[0] is the total. A fresh model has every
// freq 1. update() adds 1 to a symbol's frequency, halving all frequencies
// first when the total has reached kMaxFrequency (16383), which keeps the
// total below 2^14 as the 16-bit coder requires.
// n must be in 1..kMaxSymbols; init() reuses its storage (no allocation once
// the capacity has been reached).
#pragma once

#include <cstdint>
#include <vector>

namespace fba::codec {

class ArithModel {
 public:
  static constexpr int kMaxFrequency = 16383;
  static constexpr int kMaxSymbols = kMaxFrequency;  // a larger alphabet cannot be coded

  // Uniform model over n symbols (1 <= n <= kMaxSymbols).
  void init(int n);
  int size() const { return n_; }
  std::uint32_t total() const { return static_cast<std::uint32_t>(cumul_[0]); }
  // cumul()[j] for j in 0..size().
  const std::int32_t* cumul() const { return cumul_.data(); }
  void update(int symbol);

 private:
  int n_ = 0;
  std::vector<std::int32_t> freq_;
  std::vector<std::int32_t> cumul_{0};
};

}  // namespace fba::codec
