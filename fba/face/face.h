// Face: the meshes of a head with their roles, and its MPEG-4 feature points.
//
// A face is in the MPEG-4 neutral-face frame (+X face's left, +Y up, +Z towards
// the viewer), in model units (whatever the source used). Loaders (player/,
// codec/) bring files into this frame; everything in fba/ assumes it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "fba/standard/fapu.h"
#include "fba/standard/feature_points.h"
#include "fba/standard/status.h"

namespace fba {

enum class MeshRole : std::uint8_t {
  kSkin,        // the deformable face / head surface (muscles, jaw act on it)
  kEyeLeft,     // left eyeball (face's left, +X): rotates about its centre
  kEyeRight,
  kTeethUpper,  // follows the head
  kTeethLower,  // follows the jaw
  kTongue,      // follows the jaw, moved by FAPs 43-47
  kOther,       // hair, eyebrows, ...: see Mesh::follows
};

// What a kOther mesh moves with.
enum class Attachment : std::uint8_t {
  kHead,  // rigidly with the head (hair, throat; a mouth bag's rim follows the lips, fba/rig/skin_binding.h)
  kSkin,  // with the nearest skin surface (eyebrow meshes)
};

const char* to_string(MeshRole role);
std::optional<MeshRole> parse_mesh_role(const std::string& text);  // "skin", "eye_l", ...

// RGBA8 image, row 0 at the top.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4
};

struct Mesh {
  std::string name;
  MeshRole role = MeshRole::kSkin;
  Attachment follows = Attachment::kHead;  // only for kOther
  std::vector<glm::vec3> positions;        // model units
  std::vector<glm::vec3> normals;          // unit, per vertex (may be empty: compute_normals)
  std::vector<glm::vec2> uvs;              // optional: empty or one per vertex; v = 0 at image top
  std::vector<glm::uvec3> triangles;       // counter-clockwise seen from outside
  glm::vec4 base_color{0.8f, 0.8f, 0.8f, 1.0f};  // linear RGBA
  int texture = -1;                        // index into Face::textures, or -1
};

// Where a feature point is: a vertex of a mesh, or an explicit position
// (points that lie on no vertex, e.g. 7.1 inside the head).
struct FeaturePoint {
  int mesh = -1;    // index into Face::meshes, -1 when only `position` is given
  int vertex = -1;  // vertex index in that mesh
  glm::vec3 position{0.0f};  // neutral position, model units (always valid once loaded)
};

// Positions of every mesh of a face, positions[m] for Face::meshes[m] (model
// units): Rig::neutral, a posed frame, what the renderer draws.
using MeshPositions = std::vector<std::vector<glm::vec3>>;

struct Face {
  std::string name;
  std::vector<Mesh> meshes;
  std::vector<Image> textures;
  std::array<std::optional<FeaturePoint>, kNumFeaturePoints> fps;  // by fp_dense_index

  bool has_fp(FpId id) const;
  // Neutral position of a feature point the face has (check has_fp first).
  glm::vec3 fp_position(FpId id) const;
  void set_fp(FpId id, FeaturePoint fp);
  // Index of the first mesh with `role`, or -1.
  int find_mesh(MeshRole role) const;
  // The lookup compute_fapu() needs.
  FpLookup fp_lookup() const;
};

// Recomputes smooth per-vertex normals (area-weighted) of a mesh.
void compute_normals(Mesh& mesh);

}  // namespace fba
