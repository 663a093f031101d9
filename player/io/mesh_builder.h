// MeshBuilder: turns an indexed polygon list with separate position and
// texture-coordinate indices (OBJ, VRML IndexedFaceSet) into a Mesh with one
// UV per vertex, keeping the source numbering: vertex i = source position
// (first + i); a position used with a second, different UV index gets a
// duplicate vertex appended at the end. So feature-point vertex indices
// written against the source file stay valid.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "fba/face/face.h"

namespace fba::player {

class MeshBuilder {
 public:
  // Vertices first .. first+count-1 of `positions`; `uvs` may be null (no UVs).
  MeshBuilder(const std::vector<glm::vec3>& positions, size_t first, size_t count, const std::vector<glm::vec2>* uvs);

  // Vertex for source position `p` (absolute index, first <= p < first+count)
  // with source UV index `t` (-1: none). UVs are used as given (flip before).
  std::uint32_t vertex(size_t p, long t);
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) { mesh_.triangles.emplace_back(a, b, c); }
  // Fan-triangulates a polygon of vertex ids (n >= 3).
  void polygon(const std::vector<std::uint32_t>& ids);

  size_t triangle_count() const { return mesh_.triangles.size(); }
  // Moves the mesh out (the builder is spent).
  Mesh finish();

 private:
  const std::vector<glm::vec3>& src_positions_;
  const std::vector<glm::vec2>* src_uvs_;
  size_t first_;
  Mesh mesh_;
  std::vector<long> uv_of_;  // per vertex: source uv index, -1 unset
  std::unordered_map<std::uint64_t, std::uint32_t> duplicates_;  // (p, t) -> vertex
  bool any_uv_ = false;
};

}  // namespace fba::player
