#include "fba/face/face.h"

#include <glm/geometric.hpp>

namespace fba {

const char* to_string(MeshRole role) {
  switch (role) {
    case MeshRole::kSkin: return "skin";
    case MeshRole::kEyeLeft: return "eye_l";
    case MeshRole::kEyeRight: return "eye_r";
    case MeshRole::kTeethUpper: return "teeth_upper";
    case MeshRole::kTeethLower: return "teeth_lower";
    case MeshRole::kTongue: return "tongue";
    case MeshRole::kOther: return "other";
  }
  return "?";
}

std::optional<MeshRole> parse_mesh_role(const std::string& text) {
  for (MeshRole r : {MeshRole::kSkin, MeshRole::kEyeLeft, MeshRole::kEyeRight, MeshRole::kTeethUpper,
                     MeshRole::kTeethLower, MeshRole::kTongue, MeshRole::kOther})
    if (text == to_string(r)) return r;
  return std::nullopt;
}

bool Face::has_fp(FpId id) const {
  const int d = fp_dense_index(id);
  return d >= 0 && fps[d].has_value();
}

glm::vec3 Face::fp_position(FpId id) const { return fps[fp_dense_index(id)]->position; }

void Face::set_fp(FpId id, FeaturePoint fp) { fps[fp_dense_index(id)] = fp; }

int Face::find_mesh(MeshRole role) const {
  for (size_t i = 0; i < meshes.size(); ++i)
    if (meshes[i].role == role) return static_cast<int>(i);
  return -1;
}

FpLookup Face::fp_lookup() const {
  return [this](FpId id) -> std::optional<glm::dvec3> {
    if (!has_fp(id)) return std::nullopt;
    return glm::dvec3(fp_position(id));
  };
}

void compute_normals(Mesh& mesh) {
  mesh.normals.assign(mesh.positions.size(), glm::vec3(0.0f));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::vec3& a = mesh.positions[t.x];
    const glm::vec3& b = mesh.positions[t.y];
    const glm::vec3& c = mesh.positions[t.z];
    const glm::vec3 n = glm::cross(b - a, c - a);  // length = 2 * area: area weighting
    mesh.normals[t.x] += n;
    mesh.normals[t.y] += n;
    mesh.normals[t.z] += n;
  }
  for (glm::vec3& n : mesh.normals) {
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

}  // namespace fba
