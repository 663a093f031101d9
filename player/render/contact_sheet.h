// ContactSheet: a grid of evenly spaced frames of a sequence, each labelled
// with its frame number, for a quick look at a whole animation in one PNG.
//
// The sheet picks `cells` frames (fewer when the sequence is shorter) at
// indices round(i * (count - 1) / (cells - 1)), i = 0..cells-1, so the first
// and the last frame are always shown. Frames may be added in any order; each
// is reduced into its cell (area average) when it arrives, so memory is one
// sheet image, whatever the sequence length.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

struct ContactSheetOptions {
  int cells = 16;         // frames shown, >= 1
  int columns = 0;        // 0: ceil(sqrt(cells))
  int max_width = 1600;   // sheet width limit, pixels (thumbnails shrink to fit; never enlarge)
  int gap = 4;            // pixels between and around cells
  std::uint8_t background[3] = {16, 16, 16};
};

// Indices of the frames shown for a sequence of `count` frames (ascending, unique).
std::vector<std::int64_t> sheet_frame_indices(std::int64_t count, int cells);

class ContactSheet {
 public:
  // count: frames in the sequence (>= 1); frame_width/height: size of each
  // frame (pixels). Errors: kInvalidArgument for non-positive sizes or counts.
  Status init(std::int64_t count, int frame_width, int frame_height,
              const ContactSheetOptions& options = ContactSheetOptions{});

  // True when frame `index` (0-based in the sequence) has a cell.
  bool wants(std::int64_t index) const;
  // Reduces `frame` into its cell and prints `label` (e.g. the frame number)
  // in the cell's corner. Frames not wanted, or of another size, are ignored.
  void add(std::int64_t index, const fba::Image& frame, const std::string& label);

  const fba::Image& image() const { return sheet_; }
  const std::vector<std::int64_t>& indices() const { return indices_; }

 private:
  std::vector<std::int64_t> indices_;
  int columns_ = 1, thumb_w_ = 0, thumb_h_ = 0, gap_ = 0;
  int frame_w_ = 0, frame_h_ = 0;
  fba::Image sheet_;
};

}  // namespace fba::player
