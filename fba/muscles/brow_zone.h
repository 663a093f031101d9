// The brow zone: the skin the brow muscles (ZoneCut::kAboveEyes: frontalis,
// corrugator) may move, and how their fields meet the upper lids.
//
// The face regions (fba/face/face_regions.h) label as upper lid a band above
// the eye line as wide as the eye and as high as 1.1 times its fold FP
// (3.13/3.14): beside the eye corners and above the fold that band takes skin
// that belongs to the brow (Song's inner brow 4.1 sits 2 units above the band,
// 4 above its lid's fold line). The lid itself is the skin between the lid
// margin and the fold line through the eye corners and the fold FP (the
// recognition harness's lid polygon, tests/support/muscle_recognition.cpp): a
// brow raised by frontalis stretches the skin between the brow and that line,
// the lid below it and the eye opening stay.
#pragma once

#include <vector>

#include "fba/face/face.h"
#include "fba/face/face_regions.h"

namespace fba {

// Per skin vertex, 1 when the vertex carries an upper-lid label but lies
// outside that lid proper: beyond the x-range of its eye's corners, or above
// the fold line, in the front view (x, y), through the outer corner, the fold
// FP and the inner corner (3.7, 3.13, 3.11 left; 3.12, 3.14, 3.8 right). The
// fold FP is lowered to at most kLidBrowShare (0.7) of the way from the lid
// line ½(3.1 + 3.3) up to the brow's middle FP 4.3/4.4 (placed FPs can put the
// fold on the brow). An eye without its corners, lid or fold FPs adds nothing
// (its lid band stays the brow muscles' cut). Size: skin.positions.size().
std::vector<char> brow_skin_in_lid_band(const Face& face, const Mesh& skin, const FaceRegions& regions);

}  // namespace fba
