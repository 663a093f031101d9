// FDP sidecar JSON: our own small format (see the header), read with nlohmann-json.
#include "player/io/fdp_json.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <nlohmann/json.hpp>

#include "player/io/text_file.h"

namespace fba::player {
namespace {

using nlohmann::json;

constexpr size_t kMaxSidecarBytes = 16u << 20;

Status syntax(const std::string& where, const std::string& what) {
  return Status::error(Errc::kSyntax, where + ": " + what);
}

std::string type_name(const json& j) { return j.type_name(); }

Status parse_binding(const std::string& src, const std::string& key, const json& value, FdpBinding* b) {
  const std::string where = src + ": feature_points: " + key;
  if (value.is_number_integer()) {
    const long long v = value.get<long long>();
    if (v < 0) return Status::error(Errc::kOutOfRange, where + ": vertex " + std::to_string(v) + " is negative");
    b->vertex = v;
    return Status::success();
  }
  if (!value.is_object()) return syntax(where, "expected a vertex index or an object, got " + type_name(value));
  for (auto it = value.begin(); it != value.end(); ++it) {
    const std::string& k = it.key();
    const json& v = it.value();
    if (k == "mesh") {
      if (v.is_string()) b->mesh = v.get<std::string>();
      else if (v.is_number_integer() && v.get<long long>() >= 0) b->mesh = std::to_string(v.get<long long>());
      else return syntax(where, "'mesh' must be a name, role or index");
    } else if (k == "vertex") {
      if (!v.is_number_integer()) return syntax(where, "'vertex' must be an integer");
      const long long vi = v.get<long long>();
      if (vi < 0) return Status::error(Errc::kOutOfRange, where + ": vertex " + std::to_string(vi) + " is negative");
      b->vertex = vi;
    } else if (k == "position") {
      if (!v.is_array() || v.size() != 3) return syntax(where, "'position' must be [x, y, z]");
      glm::vec3 p;
      for (int i = 0; i < 3; ++i) {
        if (!v[static_cast<size_t>(i)].is_number()) return syntax(where, "'position' must hold numbers");
        const double d = v[static_cast<size_t>(i)].get<double>();
        if (!std::isfinite(d) || std::fabs(d) > 1e30)
          return Status::error(Errc::kOutOfRange, where + ": position is not finite");
        p[i] = static_cast<float>(d);
      }
      b->position = p;
    } else {
      return syntax(where, "unknown key '" + k + "' (expected mesh, vertex, position)");
    }
  }
  if (b->vertex < 0 && !b->position) return syntax(where, "needs a 'vertex' or a 'position'");
  return Status::success();
}

Status parse_axis_field(const std::string& src, const char* name, const json& v, std::string* out) {
  if (!v.is_string()) return syntax(src, std::string("'") + name + "' must be a string like \"+y\"");
  const std::string s = v.get<std::string>();
  const bool ok = s.size() == 2 && (s[0] == '+' || s[0] == '-') && (s[1] == 'x' || s[1] == 'y' || s[1] == 'z');
  if (!ok) return syntax(src, std::string("'") + name + "' = '" + s + "' is not one of +x -x +y -y +z -z");
  *out = s;
  return Status::success();
}

int line_of_byte(std::string_view text, size_t byte) {
  int line = 1;
  for (size_t i = 0; i < text.size() && i < byte; ++i)
    if (text[i] == '\n') ++line;
  return line;
}

}  // namespace

MeshRole natural_role(FpId id) {
  if (id.group == 6) return MeshRole::kTongue;
  if (id == FpId{3, 5}) return MeshRole::kEyeLeft;
  if (id == FpId{3, 6}) return MeshRole::kEyeRight;
  return MeshRole::kSkin;
}

Status parse_fdp_json(std::string_view text, const std::string& src, FdpSidecar* out) {
  if (text.size() > kMaxSidecarBytes) return Status::error(Errc::kOutOfRange, src + ": file larger than 16 MiB");
  json root;
  try {
    root = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    const size_t colon = what.rfind(": ");  // drop nlohmann's "[json.exception.parse_error.101] parse error at ..." prefix
    if (colon != std::string::npos) what = what.substr(colon + 2);
    return syntax(src + ":" + std::to_string(line_of_byte(text, e.byte > 0 ? e.byte - 1 : 0)), what);
  } catch (const std::exception& e) {
    return syntax(src, e.what());
  }
  if (!root.is_object()) return syntax(src, "top level must be an object");
  FdpSidecar s;
  bool have_format = false;
  try {
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string& k = it.key();
      const json& v = it.value();
      if (k == "format") {
        if (!v.is_string() || v.get<std::string>() != "fba-fdp") return syntax(src, "'format' must be \"fba-fdp\"");
        have_format = true;
      } else if (k == "version") {
        if (!v.is_number_integer() || v.get<long long>() != 1)
          return Status::error(Errc::kUnsupported, src + ": only version 1 is supported");
      } else if (k == "up") {
        if (Status st = parse_axis_field(src, "up", v, &s.up); !st) return st;
      } else if (k == "front") {
        if (Status st = parse_axis_field(src, "front", v, &s.front); !st) return st;
      } else if (k == "scale") {
        if (!v.is_number()) return syntax(src, "'scale' must be a number");
        s.scale = v.get<double>();
        if (!std::isfinite(s.scale) || s.scale <= 0 || s.scale > 1e9)
          return Status::error(Errc::kOutOfRange, src + ": 'scale' must be > 0");
      } else if (k == "flip_textures") {
        if (!v.is_boolean()) return syntax(src, "'flip_textures' must be true or false");
        s.flip_textures = v.get<bool>();
      } else if (k == "cut_openings") {
        if (!v.is_array()) return syntax(src, "'cut_openings' must be a list of vertex lists");
        for (const json& contour : v) {
          if (!contour.is_array()) return syntax(src, "'cut_openings' must be a list of vertex lists");
          std::vector<std::uint32_t> ids;
          for (const json& i : contour) {
            if (!i.is_number_integer() || i.get<long long>() < 0 || i.get<long long>() > 0x7fffffff)
              return syntax(src, "'cut_openings' holds a bad vertex index");
            ids.push_back(static_cast<std::uint32_t>(i.get<long long>()));
          }
          s.cut_openings.push_back(std::move(ids));
        }
      } else if (k == "meshes") {
        if (!v.is_object()) return syntax(src, "'meshes' must be an object");
        for (auto m = v.begin(); m != v.end(); ++m) {
          FdpMeshInfo info;
          info.mesh = m.key();
          const std::string where = src + ": meshes: " + m.key();
          std::string role_text;
          if (m.value().is_string()) {
            role_text = m.value().get<std::string>();
          } else if (m.value().is_object()) {
            for (auto f = m.value().begin(); f != m.value().end(); ++f) {
              if (f.key() == "role" && f.value().is_string()) {
                role_text = f.value().get<std::string>();
              } else if (f.key() == "follows" && f.value().is_string()) {
                const std::string fw = f.value().get<std::string>();
                if (fw == "head") info.follows = Attachment::kHead;
                else if (fw == "skin") info.follows = Attachment::kSkin;
                else return syntax(where, "'follows' must be \"head\" or \"skin\"");
              } else {
                return syntax(where, "unknown key '" + f.key() + "' (expected role, follows)");
              }
            }
          } else {
            return syntax(where, "expected a role string or an object");
          }
          const auto role = parse_mesh_role(role_text);
          if (!role) return syntax(where, "unknown role '" + role_text + "'");
          info.role = *role;
          s.meshes.push_back(std::move(info));
        }
      } else if (k == "feature_points") {
        if (!v.is_object()) return syntax(src, "'feature_points' must be an object");
        for (auto p = v.begin(); p != v.end(); ++p) {
          const auto id = parse_fp_id(p.key());
          if (!id) return syntax(src + ": feature_points", "'" + p.key() + "' is not a feature point");
          FdpBinding b;
          b.id = *id;
          if (Status st = parse_binding(src, p.key(), p.value(), &b); !st) return st;
          s.points.push_back(std::move(b));
        }
      } else if (k == "about" || k == "notes") {
        // free text for people
      } else {
        return syntax(src, "unknown key '" + k + "'");
      }
    }
  } catch (const std::exception& e) {  // type errors from nlohmann (should not happen: types are checked)
    return syntax(src, e.what());
  }
  if (!have_format) return syntax(src, "missing \"format\": \"fba-fdp\"");
  *out = std::move(s);
  return Status::success();
}

Status read_fdp_json(const std::string& path, FdpSidecar* out) {
  std::string text;
  if (Status st = read_text_file(path, &text); !st) return st;
  return parse_fdp_json(text, path, out);
}

std::string write_fdp_json(const FdpSidecar& s) {
  json root = json::object();
  root["format"] = "fba-fdp";
  root["version"] = 1;
  if (!s.up.empty()) root["up"] = s.up;
  if (!s.front.empty()) root["front"] = s.front;
  if (s.scale != 1.0) root["scale"] = s.scale;
  if (s.flip_textures) root["flip_textures"] = true;
  if (!s.cut_openings.empty()) root["cut_openings"] = s.cut_openings;
  if (!s.meshes.empty()) {
    json meshes = json::object();
    for (const FdpMeshInfo& m : s.meshes) {
      json o = json::object();
      o["role"] = to_string(m.role);
      if (m.follows) o["follows"] = *m.follows == Attachment::kSkin ? "skin" : "head";
      meshes[m.mesh] = o;
    }
    root["meshes"] = meshes;
  }
  json points = json::object();
  for (const FdpBinding& b : s.points) {
    json o = json::object();
    if (!b.mesh.empty()) o["mesh"] = b.mesh;
    if (b.vertex >= 0) o["vertex"] = b.vertex;
    if (b.position) o["position"] = {(*b.position).x, (*b.position).y, (*b.position).z};
    points[to_string(b.id)] = o;
  }
  root["feature_points"] = points;
  return root.dump(2) + "\n";
}

namespace {

// Resolves a mesh reference; -1 when unknown.
int resolve_mesh(const Face& face, const std::string& ref) {
  if (ref.empty()) {
    const int skin = face.find_mesh(MeshRole::kSkin);
    return skin >= 0 ? skin : (face.meshes.empty() ? -1 : 0);
  }
  for (size_t i = 0; i < face.meshes.size(); ++i)
    if (face.meshes[i].name == ref) return static_cast<int>(i);
  if (auto role = parse_mesh_role(ref)) return face.find_mesh(*role);
  if (!ref.empty() && ref.size() < 10 && std::all_of(ref.begin(), ref.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const long idx = std::stol(ref);
    if (idx < static_cast<long>(face.meshes.size())) return static_cast<int>(idx);
  }
  return -1;
}

}  // namespace

Status apply_fdp(const FdpSidecar& s, const std::string& src, Face* face, std::vector<std::string>* warnings) {
  for (const FdpMeshInfo& m : s.meshes) {
    const int mi = resolve_mesh(*face, m.mesh);
    if (mi < 0)
      return Status::error(Errc::kInvalidArgument, src + ": meshes: unknown mesh '" + m.mesh + "'");
    face->meshes[static_cast<size_t>(mi)].role = m.role;
    if (m.follows) face->meshes[static_cast<size_t>(mi)].follows = *m.follows;
  }
  std::array<bool, kNumFeaturePoints> bound_here{};
  for (const FdpBinding& b : s.points) {
    const std::string name = to_string(b.id);
    FeaturePoint fp;
    if (b.vertex >= 0) {
      const int mi = resolve_mesh(*face, b.mesh);
      if (mi < 0)
        return Status::error(Errc::kInvalidArgument, src + ": " + name + ": unknown mesh '" + b.mesh + "'");
      const Mesh& mesh = face->meshes[static_cast<size_t>(mi)];
      if (b.vertex >= static_cast<long long>(mesh.positions.size()))
        return Status::error(Errc::kOutOfRange, src + ": " + name + ": vertex " + std::to_string(b.vertex) +
                                                    " out of range (mesh '" + mesh.name + "' has " +
                                                    std::to_string(mesh.positions.size()) + ")");
      fp.mesh = mi;
      fp.vertex = static_cast<int>(b.vertex);
      fp.position = b.position ? *b.position : mesh.positions[static_cast<size_t>(b.vertex)];
    } else {
      fp.position = *b.position;
    }
    const int dense = fp_dense_index(b.id);
    if (bound_here[static_cast<size_t>(dense)]) {
      const FeaturePoint& old = *face->fps[static_cast<size_t>(dense)];
      const MeshRole want = natural_role(b.id);
      const bool old_natural = old.mesh >= 0 && face->meshes[static_cast<size_t>(old.mesh)].role == want;
      const bool new_natural = fp.mesh >= 0 && face->meshes[static_cast<size_t>(fp.mesh)].role == want;
      const std::string new_mesh = fp.mesh >= 0 ? face->meshes[static_cast<size_t>(fp.mesh)].name : "position";
      if (new_natural && !old_natural) {
        if (warnings) warnings->push_back(src + ": " + name + ": using the binding on '" + new_mesh + "' (" + to_string(want) + ")");
      } else {
        if (warnings) warnings->push_back(src + ": " + name + ": ignoring a second binding on '" + new_mesh + "'");
        continue;
      }
    }
    bound_here[static_cast<size_t>(dense)] = true;
    face->set_fp(b.id, fp);
  }
  return Status::success();
}

}  // namespace fba::player
