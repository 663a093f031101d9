// Based on: shared/spec/mpeg4-fba.md §5.7 (model init and update); Fenwick
// (1994) "A new data structure for cumulative frequency tables" for the sums.
#include "codec/arith_model.h"

#include <cassert>
#include <cstddef>

namespace fba::codec {

void ArithModel::init(int n) {
  assert(n >= 1 && n <= kMaxSymbols);
  n_ = n;
  freq_.assign(static_cast<size_t>(n), 1);
  top_bit_ = 1;
  while (top_bit_ * 2 <= n) top_bit_ *= 2;
  rebuild();
}

void ArithModel::rebuild() {
  tree_.assign(static_cast<size_t>(n_) + 1, 0);
  std::int32_t* t = tree_.data();
  std::uint32_t sum = 0;
  for (int i = 1; i <= n_; ++i) {
    t[i] += freq_[i - 1];
    sum += static_cast<std::uint32_t>(freq_[i - 1]);
    const int parent = i + (i & -i);
    if (parent <= n_) t[parent] += t[i];
  }
  total_ = sum;
}

std::uint32_t ArithModel::prefix(int j) const {
  std::uint32_t s = 0;
  for (int i = j; i > 0; i -= i & -i) s += static_cast<std::uint32_t>(tree_[i]);
  return s;
}

int ArithModel::find(std::uint32_t cum, std::uint32_t* cumul_s) const {
  // cumul[s+1] <= cum < cumul[s]  <=>  prefix(s) <= t < prefix(s+1), t = total-1-cum.
  std::uint32_t rem = total_ - 1 - cum;
  int pos = 0;
  for (int step = top_bit_; step > 0; step >>= 1) {
    const int next = pos + step;
    if (next <= n_ && static_cast<std::uint32_t>(tree_[next]) <= rem) {
      pos = next;
      rem -= static_cast<std::uint32_t>(tree_[next]);
    }
  }
  // pos = s; prefix(s) = t - rem.
  *cumul_s = total_ - ((total_ - 1 - cum) - rem);
  return pos;
}

void ArithModel::update(int symbol) {
  assert(symbol >= 0 && symbol < n_);
  if (total_ >= static_cast<std::uint32_t>(kMaxFrequency)) {
    for (int j = 0; j < n_; ++j) freq_[j] = (freq_[j] + 1) / 2;
    rebuild();
  }
  ++freq_[symbol];
  ++total_;
  for (int i = symbol + 1; i <= n_; i += i & -i) ++tree_[i];
}

}  // namespace fba::codec
