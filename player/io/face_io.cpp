// load_face: format dispatch, sidecar FDP, orientation, check.
#include "player/io/face_io.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <glm/mat3x3.hpp>

#include "player/io/fdp_json.h"
#include "player/io/xface_fdp.h"
#include "fba/face/face_check.h"
#include "fba/face/fp_placement.h"
#include "fba/face/mouth_cut.h"
#include "player/io/gltf_face.h"
#include "player/io/obj_face.h"
#include "player/io/off_face.h"
#include "player/io/vrml_face.h"

namespace fba::player {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool contains(const std::string& s, const char* w) { return s.find(w) != std::string::npos; }

// Roles for files that carry none: by name, then the largest unnamed mesh is the skin.
void guess_roles(Face* face) {
  for (Mesh& m : face->meshes) {
    const std::string n = lower(m.name);
    const bool left = contains(n, "left") || (n.size() > 2 && (n.compare(n.size() - 2, 2, "_l") == 0));
    const bool right = contains(n, "right") || (n.size() > 2 && (n.compare(n.size() - 2, 2, "_r") == 0));
    if (contains(n, "tongue")) m.role = MeshRole::kTongue;
    else if ((contains(n, "teeth") || contains(n, "tooth")) && (contains(n, "low") || contains(n, "bottom")))
      m.role = MeshRole::kTeethLower;
    else if (contains(n, "teeth") || contains(n, "tooth")) m.role = MeshRole::kTeethUpper;
    else if ((contains(n, "eyeball") || contains(n, "pupil") || contains(n, "eye")) && !contains(n, "brow") &&
             !contains(n, "blow") && !contains(n, "lash") && !contains(n, "lid") && (left || right))
      m.role = left ? MeshRole::kEyeLeft : MeshRole::kEyeRight;
    else if (contains(n, "brow") || contains(n, "blow") || contains(n, "lash") || contains(n, "lid")) {
      m.role = MeshRole::kOther;
      m.follows = Attachment::kSkin;
    } else if (contains(n, "hair") || contains(n, "throat") || contains(n, "neck") || contains(n, "cap")) {
      m.role = MeshRole::kOther;
      m.follows = Attachment::kHead;
    } else if (contains(n, "head") || contains(n, "face") || contains(n, "skin")) {
      m.role = MeshRole::kSkin;
    } else {
      m.role = MeshRole::kOther;
    }
  }
  if (face->find_mesh(MeshRole::kSkin) >= 0) return;
  size_t best = face->meshes.size();
  for (size_t i = 0; i < face->meshes.size(); ++i) {
    const Mesh& m = face->meshes[i];
    if (m.role != MeshRole::kOther || m.follows == Attachment::kSkin) continue;
    if (best == face->meshes.size() || m.positions.size() > face->meshes[best].positions.size()) best = i;
  }
  if (best < face->meshes.size()) face->meshes[best].role = MeshRole::kSkin;
}

// Parses "+x".."-z" into a unit axis index and sign.
bool parse_axis(const std::string& s, int* axis, int* sign) {
  if (s.size() != 2 || (s[0] != '+' && s[0] != '-')) return false;
  const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(s[1])));
  if (c < 'x' || c > 'z') return false;
  *axis = c - 'x';
  *sign = s[0] == '+' ? 1 : -1;
  return true;
}

// Signed volume of a mesh about its centroid (positive for outward winding of
// a closed or nearly closed surface). Based on: the divergence theorem,
// V = 1/6 sum (a . (b x c)).
double signed_volume(const Mesh& m) {
  glm::dvec3 c(0.0);
  for (const glm::vec3& p : m.positions) c += glm::dvec3(p);
  if (m.positions.empty()) return 0.0;
  c /= static_cast<double>(m.positions.size());
  double v = 0;
  for (const glm::uvec3& t : m.triangles) {
    const glm::dvec3 a = glm::dvec3(m.positions[t.x]) - c, b = glm::dvec3(m.positions[t.y]) - c,
                     d = glm::dvec3(m.positions[t.z]) - c;
    v += glm::dot(a, glm::cross(b, d));
  }
  return v / 6.0;
}

}  // namespace

Status fix_inside_out(Face* face, std::vector<std::string>* warnings) {
  for (Mesh& m : face->meshes) {
    if (m.role != MeshRole::kSkin && m.role != MeshRole::kEyeLeft && m.role != MeshRole::kEyeRight) continue;
    if (signed_volume(m) >= 0) continue;
    for (glm::uvec3& t : m.triangles) std::swap(t.y, t.z);
    m.normals.clear();
    if (warnings) warnings->push_back("mesh '" + m.name + "' was wound inside out (negative volume): triangles flipped");
  }
  return Status::success();
}

Status orient_face(const std::string& up, const std::string& front, double scale, Face* face) {
  int ua = 1, us = 1, fa = 2, fs = 1;
  if (!up.empty() && !parse_axis(up, &ua, &us))
    return Status::error(Errc::kInvalidArgument, "up axis '" + up + "' is not one of +x -x +y -y +z -z");
  if (!front.empty() && !parse_axis(front, &fa, &fs))
    return Status::error(Errc::kInvalidArgument, "front axis '" + front + "' is not one of +x -x +y -y +z -z");
  if (ua == fa) return Status::error(Errc::kInvalidArgument, "up '" + up + "' and front '" + front + "' are the same axis");
  if (!(scale > 0) || !std::isfinite(scale)) return Status::error(Errc::kInvalidArgument, "scale must be > 0");
  // Rows of R: new X = up x front (right-handed), new Y = up, new Z = front, in source coordinates.
  glm::dvec3 y(0.0), z(0.0);
  y[ua] = us;
  z[fa] = fs;
  const glm::dvec3 x = glm::cross(y, z);
  if (ua == 1 && us == 1 && fa == 2 && fs == 1 && scale == 1.0) return Status::success();
  auto map = [&](const glm::vec3& p) {
    const glm::dvec3 q(p);
    return glm::vec3(glm::dot(x, q) * scale, glm::dot(y, q) * scale, glm::dot(z, q) * scale);
  };
  auto map_dir = [&](const glm::vec3& n) {
    const glm::dvec3 q(n);
    return glm::vec3(glm::dot(x, q), glm::dot(y, q), glm::dot(z, q));
  };
  for (Mesh& m : face->meshes) {
    for (glm::vec3& p : m.positions) p = map(p);
    for (glm::vec3& n : m.normals) n = map_dir(n);
  }
  for (auto& fp : face->fps)
    if (fp) fp->position = map(fp->position);
  return Status::success();
}

Status resolve_fp_positions(Face* face) {
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    auto& fp = face->fps[static_cast<size_t>(d)];
    if (!fp || fp->mesh < 0) continue;
    const std::string name = to_string(fp_from_dense_index(d));
    if (fp->mesh >= static_cast<int>(face->meshes.size()))
      return Status::error(Errc::kOutOfRange, "feature point " + name + ": mesh " + std::to_string(fp->mesh) + " does not exist");
    const Mesh& m = face->meshes[static_cast<size_t>(fp->mesh)];
    if (fp->vertex < 0 || fp->vertex >= static_cast<int>(m.positions.size()))
      return Status::error(Errc::kOutOfRange, "feature point " + name + ": vertex " + std::to_string(fp->vertex) +
                                                  " out of range (mesh '" + m.name + "' has " + std::to_string(m.positions.size()) + ")");
    fp->position = m.positions[static_cast<size_t>(fp->vertex)];
  }
  return Status::success();
}

Status load_face(const std::string& path, const FaceLoadOptions& options, Face* face, std::vector<std::string>* warnings) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  Face f;
  Status st;
  if (ext == ".gltf" || ext == ".glb") st = read_gltf_face(path, &f, warnings);
  else if (ext == ".obj") st = read_obj_face(path, &f, warnings);
  else if (ext == ".off") st = read_off_face(path, &f, warnings);
  else if (ext == ".wrl" || ext == ".vrml") st = read_vrml_face(path, &f, warnings);
  else if (!std::filesystem::exists(path)) return Status::error(Errc::kIoError, path + ": cannot open (no such file)");
  else return Status::error(Errc::kUnsupported, path + ": unknown face format '" + ext + "' (expected .glb .gltf .obj .off .wrl)");
  if (!st) return st;
  if (f.find_mesh(MeshRole::kSkin) < 0) guess_roles(&f);

  std::string up = options.up, front = options.front;
  double scale = options.scale;
  bool flip_textures = options.flip_textures;
  if (!options.fdp_path.empty()) {
    FdpSidecar sidecar;
    const std::string fext = lower(std::filesystem::path(options.fdp_path).extension().string());
    if (fext == ".fdp" || fext == ".xml") st = read_xface_fdp(options.fdp_path, &sidecar);
    else st = read_fdp_json(options.fdp_path, &sidecar);
    if (!st) return st;
    if (st = apply_fdp(sidecar, options.fdp_path, &f, warnings); !st) return st;
    if (up.empty()) up = sidecar.up;
    if (front.empty()) front = sidecar.front;
    if (scale == 1.0) scale = sidecar.scale;
    flip_textures = flip_textures || sidecar.flip_textures;
    if (!sidecar.cut_openings.empty()) {
      const int skin = f.find_mesh(MeshRole::kSkin);
      if (skin < 0) return Status::error(Errc::kInvalidMesh, options.fdp_path + ": cut_openings: the face has no skin mesh");
      const size_t removed = cut_openings(&f.meshes[static_cast<size_t>(skin)], sidecar.cut_openings);
      if (warnings)
        warnings->push_back(options.fdp_path + ": cut_openings removed " + std::to_string(removed) + " triangles");
    }
  }
  if (flip_textures) {
    for (Image& img : f.textures) {
      const size_t row = static_cast<size_t>(img.width) * 4;
      for (int y = 0; y < img.height / 2; ++y)
        std::swap_ranges(img.rgba.begin() + static_cast<long>(row * static_cast<size_t>(y)),
                         img.rgba.begin() + static_cast<long>(row * static_cast<size_t>(y + 1)),
                         img.rgba.begin() + static_cast<long>(row * static_cast<size_t>(img.height - 1 - y)));
    }
  }
  if (st = orient_face(up, front, scale, &f); !st) return st;
  if (st = resolve_fp_positions(&f); !st) return st;
  if (st = fix_inside_out(&f, warnings); !st) return st;
  std::string mouth_note;  // a mouth closed in the mesh is cut open (fba/face/mouth_cut.h)
  if (st = open_closed_mouth(&f, &mouth_note); !st) return Status::error(st.code, path + ": " + st.message);
  if (!mouth_note.empty() && warnings) warnings->push_back(path + ": " + mouth_note);
  for (Mesh& m : f.meshes)
    if (m.normals.size() != m.positions.size()) compute_normals(m);
  if (options.check) {
    FaceCheckOptions co;
    co.require_fapu = options.require_fapu;
    FaceReport report;
    if (st = check_face(f, co, &report); !st) return Status::error(st.code, path + ": " + st.message);
    if (warnings)
      for (const std::string& w : report.warnings) warnings->push_back(path + ": " + w);
  }
  *face = std::move(f);
  return Status::success();
}

}  // namespace fba::player
