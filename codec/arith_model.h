// ArithModel: the adaptive frequency model of the FBA arithmetic coder.
//
// Based on: shared/spec/mpeg4-fba.md §5.7 (visage FBADecoder init_arith(),
// update(); H.263 Annex E syntax-based arithmetic coding).
//
// An alphabet of n symbols (0..n-1) with frequencies freq[j] >= 1. The coder
// uses the descending cumulative frequency cumul[j] = sum of freq[j..n-1]
// (cumul[0] = total, cumul[n] = 0). A fresh model has every freq 1. update()
// adds 1 to a symbol's frequency, first halving all frequencies
// (freq = (freq + 1) / 2) when the total has reached kMaxFrequency (16383), which
// keeps the total below 2^14 as the 16-bit coder requires.
//
// Storage: the frequencies plus a Fenwick tree of their prefix sums, so that
// find(), cumul() and update() cost O(log n) rather than the reference
// implementation's O(n) walk (the real streams use alphabets of 3721 symbols).
// The values are identical to the reference's. n must be in 1..kMaxSymbols;
// init() reuses its storage (no allocation once the capacity has been reached).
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
  std::uint32_t total() const { return total_; }
  std::uint32_t freq(int symbol) const { return static_cast<std::uint32_t>(freq_[symbol]); }
  // cumul[j] for j in 0..size().
  std::uint32_t cumul(int j) const { return total_ - prefix(j); }
  // The symbol s with cumul[s+1] <= cum < cumul[s] (cum < total); *cumul_s = cumul[s].
  int find(std::uint32_t cum, std::uint32_t* cumul_s) const;
  void update(int symbol);

 private:
  std::uint32_t prefix(int j) const;  // freq[0] + ... + freq[j-1]
  void rebuild();

  int n_ = 0;
  int top_bit_ = 0;  // highest power of two <= n
  std::uint32_t total_ = 0;
  std::vector<std::int32_t> freq_;
  std::vector<std::int32_t> tree_;  // Fenwick tree, 1-based
};

}  // namespace fba::codec
