// The glTF 2.0 writer core shared by write_gltf_face (player/io/gltf_face.h: a
// static face) and export_gltf (player/gltf/gltf_export.h: a rigged, animated
// face): one buffer with a byte budget, accessors, the face's textures,
// feature-point extras and mesh blocks, and serialisation. Both writers use it,
// so a face is written the same way by both:
//   - textures: PNG in the buffer, one sampler (LINEAR / LINEAR_MIPMAP_LINEAR,
//     REPEAT in s and t); a 0x0 image is not embedded and a mesh using it gets
//     no texture (its base colour only); a texture only on a mesh with UVs;
//   - per mesh: POSITION (min/max), NORMAL (unit length: the mesh's normals
//     normalised, computed from the triangles when it has none), TEXCOORD_0
//     when every vertex has a UV, indices (unsigned short up to 65535
//     vertices, else unsigned int), a material (base colour factor, texture,
//     metallic 0, roughness 0.8, BLEND when alpha < 1, double-sided only for
//     role kOther), one node without a transform, extras.mpeg4 {role, follows,
//     feature_points};
//   - feature points on a vertex in their mesh's extras, the others (mesh -1)
//     in the scene's extras with their position; a feature point naming a mesh
//     or vertex that does not exist is an error (kInvalidArgument).
// The body writer (write_gltf_body, player/io/body_gltf.h) uses its buffer and
// accessors (GltfBuilder) too. Internal to the player's glTF writers (the
// header exposes tinygltf types).
//
// Based on: the glTF 2.0 specification §3.6 (buffers, 4-byte aligned views,
// accessors; sparse accessors without a bufferView read as zeros), §3.7.2.1
// (POSITION needs min/max, NORMAL unit length), §3.8 (textures, samplers),
// §3.9 (materials), §4.4 (GLB).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <tiny_gltf.h>

#include "fba/face/face.h"
#include "fba/standard/status.h"

namespace fba::player {

// A glTF model with one buffer that grows under a byte budget: once a view
// would go past `max_bytes`, nothing more is copied and over_budget() is true
// (the caller reports the error; the model is then incomplete).
class GltfBuilder {
 public:
  explicit GltfBuilder(std::string generator, std::size_t max_bytes = std::size_t{1} << 31);

  tinygltf::Model model;

  bool over_budget() const { return over_; }
  std::size_t bytes() const { return model.buffers[0].data.size(); }

  // A buffer view over a copy of `size` bytes, 4-byte aligned; target 0 = none.
  int add_view(const void* data, std::size_t size, int target);
  int add_accessor(int view, int component, int type, std::size_t count, std::vector<double> lo = {},
                   std::vector<double> hi = {});
  // VEC3 float accessor with min/max (POSITION and morph targets need them).
  int add_vec3(const std::vector<glm::vec3>& v, int target);
  // Float SCALAR / VECn / MATn accessor without a buffer target (animation
  // data, matrices); min/max per component when `with_bounds`.
  int add_floats(const std::vector<float>& v, int type, std::size_t count, bool with_bounds);
  // A morph-target POSITION accessor for a mesh of `n` vertices: deltas[i] at
  // vertex index[i] (ascending, unique), 0 elsewhere. Sparse when that is
  // smaller (and always when nothing moves: a sparse accessor needs one entry).
  int add_target(std::size_t n, const std::uint32_t* index, const glm::vec3* deltas, std::size_t count);

 private:
  std::size_t max_bytes_;
  bool over_ = false;
  std::vector<std::uint16_t> scratch16_;
  std::vector<glm::vec3> scratch3_;
};

// Checks what both writers need of every mesh: vertices, finite positions,
// triangles inside the mesh. Errors: kInvalidMesh ("mesh 'skin': ...").
Status check_face_meshes(const Face& face);

// Embeds the face's textures; (*texture_of)[t] is the glTF texture of face
// texture t, or -1 (0x0 image). Errors: PNG encoding ("texture 2: ...").
Status add_face_textures(const Face& face, GltfBuilder* b, std::vector<int>* texture_of);

// Feature points split as the extras hold them (see above).
struct FeaturePointExtras {
  std::vector<tinygltf::Value::Object> mesh;  // per face mesh: "2.1" -> vertex
  tinygltf::Value::Object scene;              // "7.1" -> {"position": [x, y, z]}
};
Status feature_point_extras(const Face& face, FeaturePointExtras* out);

// The primitive of face mesh `mi` with the attributes above and its material
// (added to the model). Callers add more attributes and morph targets.
tinygltf::Primitive face_primitive(const Face& face, std::size_t mi, const std::vector<int>& texture_of,
                                   GltfBuilder* b);

// Adds the glTF mesh (the primitive, extras.mpeg4 with `fps`, and when
// `target_names` is not empty extras.targetNames + all-zero mesh.weights plus
// `mpeg4_more` merged into extras.mpeg4) and its node; returns the node index.
int add_face_mesh_node(const Mesh& mesh, tinygltf::Primitive primitive, const tinygltf::Value::Object& fps,
                       const std::vector<std::string>& target_names, const tinygltf::Value::Object& mpeg4_more,
                       GltfBuilder* b);

// Adds scene 0 (the default) named after the face ("face" when unnamed) with
// `nodes` and extras.mpeg4 {version 1, feature_points}.
void add_face_scene(const Face& face, std::vector<int> nodes, const tinygltf::Value::Object& scene_fps,
                    GltfBuilder* b);

// The model as .glb (binary) or .gltf JSON with the buffer as a data: URI.
// Errors: kIoError (tinygltf could not serialise).
Status serialise_gltf(GltfBuilder& b, bool binary, std::vector<std::uint8_t>* out);

// Unit normals of a mesh (computed when it has none; (0, 0, 1) for a zero or
// non-finite normal).
std::vector<glm::vec3> unit_normals(const Mesh& mesh);

tinygltf::Value string_array(const std::vector<std::string>& names);
tinygltf::Value vec3_value(const glm::vec3& v);

}  // namespace fba::player
