// Wavefront OBJ reader. Based on: the OBJ/MTL text format (v, vt, f with
// v/vt/vn triplets and negative relative indices; mtllib/usemtl; Kd, map_Kd).
#include "player/io/obj_face.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "player/io/image_file.h"
#include "player/io/mesh_builder.h"

namespace fba::player {
namespace {

struct Corner {
  long p;  // absolute 0-based
  long t;  // -1 none
};

struct Group {
  std::string name;
  std::string material;
  std::vector<std::vector<Corner>> faces;
  int line = 0;
};

struct Material {
  glm::vec4 kd{0.8f, 0.8f, 0.8f, 1.0f};
  std::string map_kd;
};

bool parse_float(const std::string& s, float* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v) || std::fabs(v) > 3e38) return false;
  *out = static_cast<float>(v);
  return true;
}

// OBJ index (1-based or negative relative) to absolute 0-based; -2 on error.
long parse_index(const std::string& s, size_t count) {
  if (s.empty() || s.size() > 12) return -2;
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (*end != '\0' || v == 0) return -2;
  const long abs = v > 0 ? v - 1 : static_cast<long>(count) + v;
  if (abs < 0 || abs >= static_cast<long>(count)) return -2;
  return abs;
}

void read_mtl(const std::filesystem::path& path, std::map<std::string, Material>* out, std::vector<std::string>* warnings) {
  std::ifstream in(path);
  if (!in) {
    if (warnings) warnings->push_back(path.string() + ": material library not found (using default colour)");
    return;
  }
  std::string line, current;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "newmtl") {
      ls >> current;
      (*out)[current] = Material{};
    } else if (key == "Kd" && out->count(current)) {
      float r = 0.8f, g = 0.8f, b = 0.8f;
      ls >> r >> g >> b;
      (*out)[current].kd = glm::vec4(r, g, b, 1.0f);
    } else if (key == "map_Kd" && out->count(current)) {
      std::string rest;
      std::getline(ls, rest);
      const size_t s = rest.find_first_not_of(" \t");
      if (s != std::string::npos) rest = rest.substr(s);
      while (!rest.empty() && (rest.back() == '\r' || rest.back() == ' ')) rest.pop_back();
      (*out)[current].map_kd = rest;
    }
  }
}

}  // namespace

Status read_obj_face(const std::string& path, Face* face, std::vector<std::string>* warnings) {
  std::ifstream in(path);
  if (!in) return Status::error(Errc::kIoError, path + ": cannot open");
  const std::filesystem::path fspath(path);
  std::vector<glm::vec3> positions;
  std::vector<glm::vec2> uvs;
  std::vector<Group> groups(1);
  groups[0].name = fspath.stem().string();
  std::vector<std::string> mtllibs;
  std::string line;
  int lineno = 0;
  auto fail = [&](const std::string& what) {
    return Status::error(Errc::kSyntax, path + ":" + std::to_string(lineno) + ": " + what);
  };
  std::string current_material;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key) || key[0] == '#') continue;
    if (key == "v") {
      std::string a, b, c;
      ls >> a >> b >> c;
      glm::vec3 p;
      if (!parse_float(a, &p.x) || !parse_float(b, &p.y) || !parse_float(c, &p.z))
        return fail("bad vertex position");
      positions.push_back(p);
    } else if (key == "vt") {
      std::string a, b;
      ls >> a >> b;
      glm::vec2 t(0.0f);
      if (!parse_float(a, &t.x) || (!b.empty() && !parse_float(b, &t.y))) return fail("bad texture coordinate");
      t.y = 1.0f - t.y;  // OBJ v runs up from the image bottom; Mesh::uvs run down from the top
      uvs.push_back(t);
    } else if (key == "f") {
      std::vector<Corner> poly;
      std::string tok;
      while (ls >> tok) {
        const size_t s1 = tok.find('/');
        const std::string ps = tok.substr(0, s1);
        std::string ts;
        if (s1 != std::string::npos) {
          const size_t s2 = tok.find('/', s1 + 1);
          ts = tok.substr(s1 + 1, s2 == std::string::npos ? std::string::npos : s2 - s1 - 1);
        }
        Corner c{parse_index(ps, positions.size()), -1};
        if (c.p < 0) return fail("vertex index '" + ps + "' out of range (" + std::to_string(positions.size()) + " vertices so far)");
        if (!ts.empty()) {
          c.t = parse_index(ts, uvs.size());
          if (c.t < 0) return fail("texture index '" + ts + "' out of range");
        }
        poly.push_back(c);
        if (poly.size() > 100000) return fail("polygon too large");
      }
      if (poly.size() < 3) return fail("face with fewer than 3 vertices");
      if (groups.back().faces.empty()) groups.back().line = lineno;
      if (groups.back().material.empty()) groups.back().material = current_material;
      if (groups.back().material != current_material) {  // material change inside a group: new mesh
        Group g;
        g.name = groups.back().name + "_" + current_material;
        g.material = current_material;
        groups.push_back(std::move(g));
      }
      groups.back().faces.push_back(std::move(poly));
    } else if (key == "o" || key == "g") {
      std::string name;
      std::getline(ls, name);
      const size_t s = name.find_first_not_of(" \t");
      name = s == std::string::npos ? "" : name.substr(s);
      if (name.empty()) name = fspath.stem().string();
      if (groups.back().faces.empty()) {
        groups.back().name = name;
      } else {
        Group g;
        g.name = name;
        groups.push_back(std::move(g));
      }
    } else if (key == "usemtl") {
      ls >> current_material;
    } else if (key == "mtllib") {
      std::string name;
      ls >> name;
      mtllibs.push_back(name);
    }
    // vn, s, l, p and others: not needed (normals are recomputed).
  }
  if (in.bad()) return Status::error(Errc::kIoError, path + ": read error");

  std::map<std::string, Material> materials;
  for (const std::string& lib : mtllibs) read_mtl(fspath.parent_path() / lib, &materials, warnings);

  Face result;
  result.name = fspath.stem().string();
  std::map<std::string, int> texture_of_file;
  for (const Group& g : groups) {
    if (g.faces.empty()) continue;
    long lo = static_cast<long>(positions.size()), hi = -1;
    for (const auto& poly : g.faces)
      for (const Corner& c : poly) {
        lo = std::min(lo, c.p);
        hi = std::max(hi, c.p);
      }
    MeshBuilder builder(positions, static_cast<size_t>(lo), static_cast<size_t>(hi - lo + 1), uvs.empty() ? nullptr : &uvs);
    std::vector<std::uint32_t> ids;
    for (const auto& poly : g.faces) {
      ids.clear();
      for (const Corner& c : poly) ids.push_back(builder.vertex(static_cast<size_t>(c.p), c.t));
      builder.polygon(ids);
    }
    Mesh mesh = builder.finish();
    mesh.name = g.name;
    auto mat = materials.find(g.material);
    if (mat != materials.end()) {
      mesh.base_color = mat->second.kd;
      if (!mat->second.map_kd.empty()) {
        const std::string tex_path = (fspath.parent_path() / mat->second.map_kd).string();
        auto known = texture_of_file.find(tex_path);
        if (known != texture_of_file.end()) {
          mesh.texture = known->second;
        } else {
          Image img;
          if (Status st = read_image_file(tex_path, &img); st) {
            mesh.texture = static_cast<int>(result.textures.size());
            texture_of_file[tex_path] = mesh.texture;
            result.textures.push_back(std::move(img));
          } else if (warnings) {
            warnings->push_back(st.message + " (texture skipped)");
          }
        }
      }
    }
    result.meshes.push_back(std::move(mesh));
  }
  if (result.meshes.empty()) return Status::error(Errc::kInvalidMesh, path + ": no faces");
  *face = std::move(result);
  return Status::success();
}

}  // namespace fba::player
