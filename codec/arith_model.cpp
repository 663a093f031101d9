// Based on: shared/spec/mpeg4-fba.md §5.7 (model init and update); Fenwick
// (1994) "A new data structure for cumulative frequency tables" for the sums.
//
// Why only the excess over 1 is stored: the decoder and the encoder start fresh
// models for every masked parameter at every intra plane (init_arith()), with
// alphabets of up to 3721 symbols, and an intra plane codes its values without
// them (uniform). Re-filling n frequencies and n tree nodes per model and intra
// plane cost far more than the coding (the fuzz harness, whose short inputs
// have many intra planes and a fresh decoder each, ran ~400 inputs/s). With the
// uniform part implicit, init() only clears what the updates since the last
// init() wrote, and storage is allocated on the first update.
#include "codec/arith_model.h"

#include <cassert>
#include <cstddef>

namespace fba::codec {

ArithModel& ArithModel::operator=(ArithModel&& other) noexcept {
  if (this == &other) return *this;
  n_ = std::exchange(other.n_, 0);
  top_bit_ = std::exchange(other.top_bit_, 0);
  total_ = std::exchange(other.total_, 0u);
  storage_ = std::move(other.storage_);
  capacity_ = std::exchange(other.capacity_, 0);
  excess_ = std::exchange(other.excess_, nullptr);
  tree_ = std::exchange(other.tree_, nullptr);
  touched_ = std::exchange(other.touched_, nullptr);
  touched_n_ = std::exchange(other.touched_n_, 0);
  return *this;
}

void ArithModel::init(int n) {
  assert(n >= 1 && n <= kMaxSymbols);
  clear_tree();
  for (int k = 0; k < touched_n_; ++k) excess_[touched_[k]] = 0;
  touched_n_ = 0;
  n_ = n;
  total_ = static_cast<std::uint32_t>(n);
  top_bit_ = 1;
  while (top_bit_ * 2 <= n) top_bit_ *= 2;
}

void ArithModel::grow() {
  // Only called with no symbol touched: the new block (all 0) is a fresh model.
  const size_t cap = static_cast<size_t>(n_);
  storage_.reset(new std::uint16_t[3 * cap + 1]());
  capacity_ = n_;
  excess_ = storage_.get();
  tree_ = excess_ + cap;
  touched_ = tree_ + cap + 1;
}

void ArithModel::clear_tree() {
  // Every non-zero node lies on the update path of a touched symbol. Paths
  // that meet share the rest of the way up, so a walk stops at a node an
  // earlier walk has already cleared (a node on a touched path is > 0 until
  // cleared).
  for (int k = 0; k < touched_n_; ++k)
    for (int i = touched_[k] + 1; i <= n_ && tree_[i] != 0; i += i & -i) tree_[i] = 0;
}

void ArithModel::add(int symbol, std::uint16_t e) {
  for (int i = symbol + 1; i <= n_; i += i & -i) tree_[i] = static_cast<std::uint16_t>(tree_[i] + e);
}

std::uint32_t ArithModel::prefix(int j) const {
  std::uint32_t s = static_cast<std::uint32_t>(j);  // the uniform part: freq 1 each
  if (touched_n_ == 0) return s;
  for (int i = j; i > 0; i -= i & -i) s += tree_[i];
  return s;
}

int ArithModel::find(std::uint32_t cum, std::uint32_t* cumul_s) const {
  if (touched_n_ == 0) {  // uniform: cumul[s] = n - s > cum >= n - s - 1
    *cumul_s = cum + 1;
    return n_ - 1 - static_cast<int>(cum);
  }
  // cumul[s+1] <= cum < cumul[s]  <=>  prefix(s) <= t < prefix(s+1), t = total-1-cum.
  std::uint32_t rem = total_ - 1 - cum;
  int pos = 0;
  for (int step = top_bit_; step > 0; step >>= 1) {
    const int next = pos + step;
    if (next > n_) continue;
    // Node `next` covers the `step` symbols pos+1..next: its excess plus 1 each.
    const std::uint32_t block = tree_[next] + static_cast<std::uint32_t>(step);
    if (block <= rem) {
      pos = next;
      rem -= block;
    }
  }
  // pos = s; prefix(s) = t - rem.
  *cumul_s = total_ - ((total_ - 1 - cum) - rem);
  return pos;
}

void ArithModel::halve() {
  // freq = (freq + 1) / 2 for every symbol is excess = excess / 2: untouched
  // symbols stay at excess 0.
  clear_tree();
  int keep = 0;
  std::uint32_t sum = 0;
  for (int k = 0; k < touched_n_; ++k) {
    const std::uint16_t s = touched_[k];
    const std::uint16_t e = static_cast<std::uint16_t>(excess_[s] / 2);
    excess_[s] = e;
    if (e == 0) continue;
    touched_[keep++] = s;
    add(s, e);
    sum += e;
  }
  touched_n_ = keep;
  total_ = static_cast<std::uint32_t>(n_) + sum;
}

void ArithModel::update(int symbol) {
  assert(symbol >= 0 && symbol < n_);
  if (capacity_ < n_) grow();  // then touched_n_ == 0 (a model with touched symbols has storage for n_)
  if (total_ >= static_cast<std::uint32_t>(kMaxFrequency)) halve();
  if (excess_[symbol]++ == 0) touched_[touched_n_++] = static_cast<std::uint16_t>(symbol);
  ++total_;
  for (int i = symbol + 1; i <= n_; i += i & -i) ++tree_[i];  // add(symbol, 1), the hot path
}

}  // namespace fba::codec
