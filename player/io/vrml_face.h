// VRML 2.0 (VRML97) face reader: enough of the language for exported heads
// such as Xface's song.WRL.
//
// Read: Transform (translation, rotation, scale, center, scaleOrientation,
// nested children), Group/Anchor/Collision children, Shape with
// IndexedFaceSet (coord Coordinate, texCoord TextureCoordinate, coordIndex,
// texCoordIndex, ccw) and Appearance (Material diffuseColor/transparency,
// ImageTexture url, loaded relative to the file). DEF/USE of Transforms and
// geometry. Everything else (lights, viewpoints, PROTO, ROUTE, normals) is
// skipped by bracket matching, with a warning per skipped node type.
//
// Each Shape becomes one Mesh named after its IndexedFaceSet DEF without the
// "-FACES" suffix of 3ds Max exports (song_head-FACES -> song_head), else
// after the enclosing Transform DEF, else "shapeN". Vertex i of a mesh is
// Coordinate point i (so Xface FDP indices stay valid); points used with
// several texture coordinates are duplicated after them. Polygons are fanned;
// UV v is flipped to Mesh's top-down convention. Positions are transformed to
// the file's world frame; no axis change.
#pragma once

#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

// Errors: kIoError, kSyntax ("file:line: what": missing "#VRML V2.0" header,
// unbalanced brackets, bad number, coordIndex out of range), kInvalidMesh
// (no IndexedFaceSet with faces). Bounded: files > 256 MiB and nesting
// deeper than 100 are rejected.
Status read_vrml_face(const std::string& path, Face* face, std::vector<std::string>* warnings);

}  // namespace fba::player
