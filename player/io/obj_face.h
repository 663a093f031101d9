// Wavefront OBJ face reader (v, vt, f, o/g, usemtl + mtllib: Kd, map_Kd).
//
// Each `o`/`g` group with faces becomes one Mesh named after the group (the
// file's stem when unnamed), its role guessed from the name (face_io). Vertex
// numbering keeps the file's: vertex i of a mesh is OBJ position
// (first + i), `first` being the smallest position index the group uses (0
// for a one-object file, so MediaPipe landmark ids stay vertex ids); vertices
// used with several texture coordinates are duplicated after those. Polygons
// are fanned into triangles; UV v is flipped to Mesh's top-down convention;
// normals are recomputed by the loader. Positions stay in the file's frame.
#pragma once

#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

// Errors: kIoError (cannot open), kSyntax ("file:line: what": bad number, bad
// or out-of-range index, face with < 3 vertices), kInvalidMesh (no faces).
// A missing .mtl or texture is a warning, not an error.
Status read_obj_face(const std::string& path, Face* face, std::vector<std::string>* warnings);

}  // namespace fba::player
