// OFF ("Object File Format", Geomview/CGAL) face reader: one mesh, vertex i =
// OFF vertex i, polygons fanned into triangles, no UVs. Positions stay in the
// file's frame (the CGAL head looks along -X: load it with front = "-x").
#pragma once

#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

// Errors: kIoError, kSyntax ("file:line: what": missing OFF header, bad
// counts, bad number, index out of range), kTruncated (fewer vertices/faces
// than announced), kInvalidMesh (no faces). Counts above 50 million are rejected.
Status read_off_face(const std::string& path, Face* face, std::vector<std::string>* warnings);

}  // namespace fba::player
