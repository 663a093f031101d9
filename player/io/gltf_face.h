// glTF 2.0 faces (.gltf / .glb): the native face format, read and written
// through tinygltf (private to gltf_face.cpp).
//
// Feature points and mesh roles live in `extras.mpeg4` objects:
//   meshes[m].extras.mpeg4 = {
//     "role": "skin" | "eye_l" | "eye_r" | "teeth_upper" | "teeth_lower" | "tongue" | "other",
//     "follows": "head" | "skin",                 // kOther meshes only (default head)
//     "feature_points": { "2.1": 152, ... }       // FP -> vertex index of primitive 0
//                      // or { "2.1": {"primitive": 1, "vertex": 20} }
//   }
//   scenes[s].extras.mpeg4 = {
//     "version": 1,
//     "feature_points": { "7.1": {"position": [x, y, z]} }   // points on no vertex,
//   }                                                          // scene (world) frame
// Without a role, one is guessed from the mesh/node name (face_io); a file
// with no extras at all loads as plain meshes (add a sidecar FDP).
//
// Reading: every primitive (modes TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN) of
// every node of the default scene (else scene 0, else all root nodes) becomes
// one fba::Mesh, its vertices transformed by the node's world matrix
// (normals by its inverse transpose; winding flipped for mirroring matrices).
// A mesh instanced by several nodes keeps its feature points on the first
// instance. POSITION must be float VEC3; NORMAL float VEC3; TEXCOORD_0 float
// or normalised unsigned byte/short VEC2; indices unsigned byte/short/int.
// Base colour factor and base colour texture (decoded to RGBA8) are kept.
//
// Writing: the glTF writer core shared with the exporter
// (player/gltf/gltf_writer.h says exactly what): one node + mesh + primitive
// per fba::Mesh (no transform), the extras above, textures embedded as PNG in
// the GLB's buffer, a material per mesh. Vertices are written as they are, so
// FP vertex indices survive a round trip; normals are written unit length.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

// Errors: kIoError (missing file), kSyntax (tinygltf's parse error, accessor
// out of its buffer, unsupported component type, "file: mesh 2 primitive 0: what"),
// kOutOfRange (an FP vertex index beyond its primitive, a bad FP id in extras:
// "file: mesh 'skin': feature point 2.1: vertex 9000 of 468").
Status read_gltf_face(const std::string& path, Face* face, std::vector<std::string>* warnings);

// One component of a glTF accessor element, stored at p (glTF 2.0 §3.6.2:
// float, signed/unsigned byte and short, unsigned int; `normalized` integers
// map to [0, 1] or [-1, 1]); 0 for any other component type. p must point at
// the component's bytes (no bounds check). What the reader above uses.
double gltf_component(const std::uint8_t* p, int component_type, bool normalized);

struct GltfWriteOptions {
  bool binary = true;         // .glb (false: .gltf JSON with a data: URI buffer)
  std::string generator = "fba";
};

// Writes a static face atomically (temp file + rename). Feature points bound
// to a vertex go to their mesh's extras; others to the scene's extras.
// Errors: kInvalidArgument (an FP's mesh or vertex out of range, a mesh without
// positions, a non-finite position, a triangle past its mesh), kIoError (cannot write).
Status write_gltf_face(const Face& face, const std::string& path, const GltfWriteOptions& options = {});

}  // namespace fba::player
