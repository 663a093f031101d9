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
// Storage: only the excess of every frequency over 1 (freq = 1 + excess), in a
// Fenwick tree of prefix sums, so that find(), cumul() and update() cost
// O(log n) rather than the reference implementation's O(n) walk (the real
// streams use alphabets of 3721 symbols). A fresh model has no excess, and the
// halving keeps excess 0 at 0 ((1 + e + 1) / 2 = 1 + e / 2), so only the symbols
// updated since init() are stored: init() and the halving cost O(updated
// symbols), not O(n), and a model that is never updated needs no storage.
// The values are identical to the reference's. n must be in 1..kMaxSymbols.
// Allocation: the first update() after an init() to a larger n than any
// before allocates (zeroed) storage for n; nothing else ever allocates.
// Move-only (it owns that storage; the raw pointers below point into it).
#pragma once

#include <cstdint>
#include <memory>
#include <utility>

namespace fba::codec {

class ArithModel {
 public:
  static constexpr int kMaxFrequency = 16383;
  static constexpr int kMaxSymbols = kMaxFrequency;  // a larger alphabet cannot be coded

  ArithModel() = default;
  // Moves leave `other` without storage and size 0 (init() it before use).
  ArithModel(ArithModel&& other) noexcept { *this = std::move(other); }
  ArithModel& operator=(ArithModel&& other) noexcept;

  // Uniform model over n symbols (1 <= n <= kMaxSymbols).
  void init(int n);
  int size() const { return n_; }
  std::uint32_t total() const { return total_; }
  std::uint32_t freq(int symbol) const { return touched_n_ == 0 ? 1u : 1u + excess_[symbol]; }
  // cumul[j] for j in 0..size().
  std::uint32_t cumul(int j) const { return total_ - prefix(j); }
  // The symbol s with cumul[s+1] <= cum < cumul[s] (cum < total); *cumul_s = cumul[s].
  int find(std::uint32_t cum, std::uint32_t* cumul_s) const;
  void update(int symbol);

 private:
  std::uint32_t prefix(int j) const;  // freq[0] + ... + freq[j-1]
  void add(int symbol, std::uint16_t e);  // excess[symbol] += e in the tree
  void clear_tree();                      // every tree node back to 0
  void halve();
  void grow();  // storage for n_ symbols, all 0

  int n_ = 0;
  int top_bit_ = 0;  // highest power of two <= n
  std::uint32_t total_ = 0;
  // One block, all 0 when fresh: excess_[0..cap) (freq - 1, 0 except at the
  // touched symbols), tree_[0..cap] (Fenwick tree of excess_, 1-based),
  // touched_[0..touched_n_) (the symbols with excess > 0, each once). The
  // total stays <= kMaxFrequency < 2^16: every excess and tree node fits 16 bits.
  std::unique_ptr<std::uint16_t[]> storage_;
  int capacity_ = 0;
  std::uint16_t* excess_ = nullptr;
  std::uint16_t* tree_ = nullptr;
  std::uint16_t* touched_ = nullptr;
  int touched_n_ = 0;  // 0: a uniform model (storage may be absent or smaller than n)
};

}  // namespace fba::codec
