#include "player/io/mesh_builder.h"

namespace fba::player {

MeshBuilder::MeshBuilder(const std::vector<glm::vec3>& positions, size_t first, size_t count,
                         const std::vector<glm::vec2>* uvs)
    : src_positions_(positions), src_uvs_(uvs), first_(first) {
  mesh_.positions.assign(positions.begin() + static_cast<long>(first), positions.begin() + static_cast<long>(first + count));
  uv_of_.assign(count, -1);
}

std::uint32_t MeshBuilder::vertex(size_t p, long t) {
  const auto local = static_cast<std::uint32_t>(p - first_);
  if (t < 0 || !src_uvs_) return local;
  any_uv_ = true;
  if (uv_of_[local] < 0 || uv_of_[local] == t) {
    uv_of_[local] = t;
    return local;
  }
  const std::uint64_t key = (static_cast<std::uint64_t>(p) << 32) | static_cast<std::uint32_t>(t);
  auto it = duplicates_.find(key);
  if (it != duplicates_.end()) return it->second;
  const auto id = static_cast<std::uint32_t>(mesh_.positions.size());
  mesh_.positions.push_back(src_positions_[p]);
  uv_of_.push_back(t);
  duplicates_.emplace(key, id);
  return id;
}

void MeshBuilder::polygon(const std::vector<std::uint32_t>& ids) {
  for (size_t i = 1; i + 1 < ids.size(); ++i) triangle(ids[0], ids[i], ids[i + 1]);
}

Mesh MeshBuilder::finish() {
  if (any_uv_) {
    mesh_.uvs.resize(mesh_.positions.size(), glm::vec2(0.0f));
    for (size_t v = 0; v < uv_of_.size(); ++v)
      if (uv_of_[v] >= 0) mesh_.uvs[v] = (*src_uvs_)[static_cast<size_t>(uv_of_[v])];
  }
  return std::move(mesh_);
}

}  // namespace fba::player
