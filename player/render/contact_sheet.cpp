// Based on: area-averaging (box filter) downscaling: each thumbnail pixel is the
// mean of the source pixels whose centres fall in its footprint.
#include "player/render/contact_sheet.h"

#include <algorithm>
#include <cmath>

#include "player/render/text_overlay.h"

namespace fba::player {

std::vector<std::int64_t> sheet_frame_indices(std::int64_t count, int cells) {
  std::vector<std::int64_t> out;
  if (count <= 0 || cells <= 0) return out;
  const std::int64_t n = std::min<std::int64_t>(count, cells);
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t v =
        n == 1 ? 0
               : static_cast<std::int64_t>(std::llround(static_cast<double>(i) * (count - 1) / (n - 1)));
    if (out.empty() || v > out.back()) out.push_back(v);
  }
  return out;
}

Status ContactSheet::init(std::int64_t count, int frame_width, int frame_height,
                          const ContactSheetOptions& options) {
  if (count < 1 || frame_width < 1 || frame_height < 1 || options.cells < 1 || options.gap < 0 ||
      options.max_width < 1 || options.columns < 0)
    return Status::error(Errc::kInvalidArgument, "contact sheet: bad size or count");
  indices_ = sheet_frame_indices(count, options.cells);
  const int n = static_cast<int>(indices_.size());
  columns_ = options.columns > 0 ? std::min(options.columns, n)
                                 : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + columns_ - 1) / columns_;
  gap_ = options.gap;
  frame_w_ = frame_width;
  frame_h_ = frame_height;
  const int avail = std::max(1, (options.max_width - gap_ * (columns_ + 1)) / columns_);
  thumb_w_ = std::min(frame_width, avail);
  thumb_h_ = std::max(1, static_cast<int>(std::lround(static_cast<double>(frame_height) * thumb_w_ / frame_width)));
  sheet_.width = columns_ * thumb_w_ + (columns_ + 1) * gap_;
  sheet_.height = rows * thumb_h_ + (rows + 1) * gap_;
  sheet_.rgba.assign(static_cast<std::size_t>(sheet_.width) * sheet_.height * 4, 255);
  for (std::size_t i = 0; i < sheet_.rgba.size(); i += 4) {
    sheet_.rgba[i + 0] = options.background[0];
    sheet_.rgba[i + 1] = options.background[1];
    sheet_.rgba[i + 2] = options.background[2];
  }
  return Status::success();
}

bool ContactSheet::wants(std::int64_t index) const {
  return std::binary_search(indices_.begin(), indices_.end(), index);
}

void ContactSheet::add(std::int64_t index, const fba::Image& frame, const std::string& label) {
  const auto it = std::lower_bound(indices_.begin(), indices_.end(), index);
  if (it == indices_.end() || *it != index) return;
  if (frame.width != frame_w_ || frame.height != frame_h_ ||
      frame.rgba.size() != static_cast<std::size_t>(frame_w_) * frame_h_ * 4)
    return;
  const int cell = static_cast<int>(it - indices_.begin());
  const int cx = gap_ + (cell % columns_) * (thumb_w_ + gap_);
  const int cy = gap_ + (cell / columns_) * (thumb_h_ + gap_);
  for (int ty = 0; ty < thumb_h_; ++ty) {
    // Source rows whose centres fall in [ty, ty+1) * frame_h / thumb_h.
    const int y0 = static_cast<int>(static_cast<std::int64_t>(ty) * frame_h_ / thumb_h_);
    const int y1 = std::max(y0 + 1, static_cast<int>(static_cast<std::int64_t>(ty + 1) * frame_h_ / thumb_h_));
    for (int tx = 0; tx < thumb_w_; ++tx) {
      const int x0 = static_cast<int>(static_cast<std::int64_t>(tx) * frame_w_ / thumb_w_);
      const int x1 = std::max(x0 + 1, static_cast<int>(static_cast<std::int64_t>(tx + 1) * frame_w_ / thumb_w_));
      unsigned sum[3] = {0, 0, 0};
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const std::uint8_t* p = &frame.rgba[(static_cast<std::size_t>(y) * frame_w_ + x) * 4];
          sum[0] += p[0];
          sum[1] += p[1];
          sum[2] += p[2];
        }
      const unsigned area = static_cast<unsigned>((y1 - y0) * (x1 - x0));
      std::uint8_t* q = &sheet_.rgba[(static_cast<std::size_t>(cy + ty) * sheet_.width + cx + tx) * 4];
      for (int c = 0; c < 3; ++c) q[c] = static_cast<std::uint8_t>((sum[c] + area / 2) / area);
      q[3] = 255;
    }
  }
  TextStyle style;
  style.scale = thumb_w_ >= 200 ? 2 : 1;
  draw_text(&sheet_, cx + style.scale, cy, label, style);
}

}  // namespace fba::player
