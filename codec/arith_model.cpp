#include "codec/arith_model.h"

#include <cassert>
#include <cstddef>

namespace fba::codec {

void ArithModel::init(int n) {
  assert(n >= 1 && n <= kMaxSymbols);
  n_ = n;
  freq_.assign(static_cast<size_t>(n), 1);
  cumul_.resize(static_cast<size_t>(n) + 1);
  for (int j = 0; j <= n; ++j) cumul_[j] = n - j;
}

void ArithModel::update(int symbol) {
  assert(symbol >= 0 && symbol < n_);
  if (cumul_[0] >= kMaxFrequency) {
    // Rescale: freq = (freq + 1) / 2, then rebuild the descending sums.
    std::int32_t cum = 0;
    for (int j = n_ - 1; j >= 0; --j) {
      freq_[j] = (freq_[j] + 1) / 2;
      cum += freq_[j];
      cumul_[j] = cum;
    }
  }
  ++freq_[symbol];
  std::int32_t* c = cumul_.data();
  for (int j = 0; j <= symbol; ++j) ++c[j];
}

}  // namespace fba::codec
