// Based on: see bvh.h (Meredith & Maddock's BVH description; ZXY Euler angles:
// for R = Rz(a) Rx(b) Ry(c), R[2][1] = sin b, R[0][1] = -sin a cos b,
// R[1][1] = cos a cos b, R[2][0] = -cos b sin c, R[2][2] = cos b cos c).
#include "player/io/bvh.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>

#include "codec/atomic_file.h"

namespace fba::player {
namespace {

constexpr double kCm = 100.0;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

// ZXY Euler angles (radians) of a rotation matrix (m[col][row], glm).
glm::dvec3 euler_zxy(const glm::dmat3& m) {
  auto r = [&](int row, int col) { return m[col][row]; };
  const double sb = std::max(-1.0, std::min(1.0, r(2, 1)));
  const double b = std::asin(sb);
  double a, c;
  if (std::abs(sb) < 1.0 - 1e-12) {
    a = std::atan2(-r(0, 1), r(1, 1));
    c = std::atan2(-r(2, 0), r(2, 2));
  } else {  // gimbal lock: put everything on Z
    c = 0.0;
    a = std::atan2(r(1, 0), r(0, 0));
  }
  return {a, b, c};  // Z, X, Y
}

void write_joint(const BvhMotion& m, std::size_t j, int depth, std::string* out) {
  const std::string pad(static_cast<std::size_t>(depth) * 2, ' ');
  const BvhJoint& bj = m.joints[j];
  char line[256];
  *out += pad + (bj.parent < 0 ? "ROOT " : "JOINT ") + bj.name + "\n" + pad + "{\n";
  std::snprintf(line, sizeof line, "%s  OFFSET %.6f %.6f %.6f\n", pad.c_str(), bj.offset.x, bj.offset.y, bj.offset.z);
  *out += line;
  *out += pad + "  CHANNELS " + std::to_string(bj.channels.size());
  for (const auto& c : bj.channels) *out += " " + c;
  *out += "\n";
  bool leaf = true;
  for (std::size_t k = 0; k < m.joints.size(); ++k)
    if (m.joints[k].parent == static_cast<int>(j)) {
      leaf = false;
      write_joint(m, k, depth + 1, out);
    }
  if (leaf) *out += pad + "  End Site\n" + pad + "  {\n" + pad + "    OFFSET 0.000000 0.000000 0.000000\n" + pad + "  }\n";
  *out += pad + "}\n";
}

}  // namespace

void bvh_frame(const std::vector<glm::quat>& local, const glm::vec3& root_position, std::vector<double>* out) {
  out->clear();
  out->push_back(root_position.x * kCm);
  out->push_back(root_position.y * kCm);
  out->push_back(root_position.z * kCm);
  for (const glm::quat& q : local) {
    const glm::dvec3 e = euler_zxy(glm::mat3_cast(glm::normalize(glm::dquat(q))));
    out->push_back(e.x * kDeg);
    out->push_back(e.y * kDeg);
    out->push_back(e.z * kDeg);
  }
}

BvhMotion bvh_skeleton(const Body& body, double frame_rate) {
  BvhMotion m;
  m.frame_time = frame_rate > 0.0 ? 1.0 / frame_rate : 0.04;
  for (const BodyJoint& j : body.joints) {
    BvhJoint b;
    b.name = j.name;
    b.parent = j.parent;
    glm::dvec3 off(j.centre);
    if (j.parent >= 0) off -= glm::dvec3(body.joints[static_cast<std::size_t>(j.parent)].centre);
    b.offset = off * kCm;
    if (j.parent < 0) b.channels = {"Xposition", "Yposition", "Zposition"};
    b.channels.insert(b.channels.end(), {"Zrotation", "Xrotation", "Yrotation"});
    m.joints.push_back(b);
  }
  return m;
}

Status write_bvh(const BvhMotion& m, const std::string& path) {
  std::size_t channels = 0;
  int roots = 0;
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    channels += m.joints[j].channels.size();
    if (m.joints[j].parent < 0) ++roots;
    else if (m.joints[j].parent >= static_cast<int>(j)) return Status::error(Errc::kInvalidArgument, "bvh: parents must come first");
  }
  if (roots != 1) return Status::error(Errc::kInvalidArgument, "bvh: exactly one root joint needed");
  std::string text = "HIERARCHY\n";
  for (std::size_t j = 0; j < m.joints.size(); ++j)
    if (m.joints[j].parent < 0) write_joint(m, j, 0, &text);
  char line[64];
  text += "MOTION\nFrames: " + std::to_string(m.frames.size()) + "\n";
  std::snprintf(line, sizeof line, "Frame Time: %.9g\n", m.frame_time);
  text += line;
  // Channel values in file (depth-first) order.
  std::vector<std::size_t> order;
  std::vector<std::size_t> first(m.joints.size(), 0);
  {
    std::size_t c = 0;
    for (std::size_t j = 0; j < m.joints.size(); ++j) first[j] = c, c += m.joints[j].channels.size();
    std::vector<std::size_t> stack;
    for (std::size_t j = 0; j < m.joints.size(); ++j)
      if (m.joints[j].parent < 0) stack.push_back(j);
    // depth-first, children in index order (the same order write_joint uses)
    std::vector<std::size_t> dfs;
    std::function<void(std::size_t)> visit = [&](std::size_t j) {
      dfs.push_back(j);
      for (std::size_t k = 0; k < m.joints.size(); ++k)
        if (m.joints[k].parent == static_cast<int>(j)) visit(k);
    };
    for (std::size_t r : stack) visit(r);
    for (std::size_t j : dfs)
      for (std::size_t k = 0; k < m.joints[j].channels.size(); ++k) order.push_back(first[j] + k);
  }
  for (const auto& f : m.frames) {
    if (f.size() != channels) return Status::error(Errc::kInvalidArgument, "bvh: a frame has the wrong number of channels");
    for (std::size_t i = 0; i < order.size(); ++i) {
      std::snprintf(line, sizeof line, i ? " %.7f" : "%.7f", f[order[i]]);
      text += line;
    }
    text += "\n";
  }
  codec::AtomicFile file;
  if (Status s = file.open(path); !s.ok()) return s;
  file.write(text);
  return file.commit();
}

Status read_bvh(const std::string& path, BvhMotion* out) {
  std::ifstream in(path);
  if (!in) return Status::error(Errc::kIoError, path + ": cannot open");
  BvhMotion m;
  std::string line;
  int line_no = 0;
  std::vector<int> stack;  // open joints (-1 for an End Site)
  auto bad = [&](const std::string& what) { return Status::error(Errc::kSyntax, path + ":" + std::to_string(line_no) + ": " + what); };
  bool motion = false;
  std::size_t declared = 0, channels = 0;
  std::vector<std::size_t> file_order;  // channel values in file order -> (joint-major) index
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    if (!motion) {
      if (tag == "HIERARCHY") continue;
      if (tag == "ROOT" || tag == "JOINT") {
        BvhJoint j;
        if (!(ls >> j.name)) return bad("joint without a name");
        j.parent = -1;
        for (auto it = stack.rbegin(); it != stack.rend(); ++it)
          if (*it >= 0) {
            j.parent = *it;
            break;
          }
        if (tag == "JOINT" && j.parent < 0) return bad("JOINT outside a ROOT");
        m.joints.push_back(j);
        stack.push_back(static_cast<int>(m.joints.size() - 1));
        std::getline(in, line);
        ++line_no;
        if (line.find('{') == std::string::npos) return bad("'{' expected");
      } else if (tag == "End") {
        stack.push_back(-1);
        std::getline(in, line);
        ++line_no;
        if (line.find('{') == std::string::npos) return bad("'{' expected");
      } else if (tag == "OFFSET") {
        glm::dvec3 o;
        if (!(ls >> o.x >> o.y >> o.z)) return bad("OFFSET needs 3 numbers");
        if (stack.empty()) return bad("OFFSET outside a joint");
        if (stack.back() >= 0) m.joints[static_cast<std::size_t>(stack.back())].offset = o;
      } else if (tag == "CHANNELS") {
        std::size_t n = 0;
        if (!(ls >> n) || n > 6 || stack.empty() || stack.back() < 0) return bad("bad CHANNELS");
        BvhJoint& j = m.joints[static_cast<std::size_t>(stack.back())];
        for (std::size_t k = 0; k < n; ++k) {
          std::string c;
          if (!(ls >> c)) return bad("CHANNELS lists fewer names than its count");
          j.channels.push_back(c);
        }
      } else if (tag == "}") {
        if (stack.empty()) return bad("unbalanced '}'");
        stack.pop_back();
      } else if (tag == "MOTION") {
        if (!stack.empty()) return bad("MOTION inside a joint");
        motion = true;
        std::vector<std::size_t> first(m.joints.size());
        for (std::size_t j = 0; j < m.joints.size(); ++j) first[j] = channels, channels += m.joints[j].channels.size();
        // File order is the order joints were declared (depth-first) = m.joints order.
        for (std::size_t i = 0; i < channels; ++i) file_order.push_back(i);
      } else {
        return bad("unexpected '" + tag + "'");
      }
      continue;
    }
    if (tag == "Frames:") {
      if (!(ls >> declared)) return bad("bad Frames:");
    } else if (tag == "Frame") {
      std::string t;
      if (!(ls >> t >> m.frame_time)) return bad("bad Frame Time:");
    } else {
      std::vector<double> f(channels);
      std::istringstream vs(line);
      for (std::size_t i = 0; i < channels; ++i)
        if (!(vs >> f[file_order[i]])) return bad("a frame needs " + std::to_string(channels) + " values");
      m.frames.push_back(std::move(f));
    }
  }
  if (!motion) return Status::error(Errc::kSyntax, path + ": no MOTION section");
  if (m.frames.size() != declared) return Status::error(Errc::kSyntax, path + ": Frames: says " + std::to_string(declared) + ", found " + std::to_string(m.frames.size()));
  *out = std::move(m);
  return Status::success();
}

glm::dquat bvh_rotation(const BvhMotion& m, std::size_t frame, std::size_t joint) {
  std::size_t c = 0;
  for (std::size_t j = 0; j < joint; ++j) c += m.joints[j].channels.size();
  glm::dquat q(1, 0, 0, 0);
  const BvhJoint& bj = m.joints[joint];
  for (std::size_t k = 0; k < bj.channels.size(); ++k) {
    const std::string& name = bj.channels[k];
    const double v = m.frames[frame][c + k] / kDeg;
    if (name == "Xrotation") q = q * glm::angleAxis(v, glm::dvec3(1, 0, 0));
    else if (name == "Yrotation") q = q * glm::angleAxis(v, glm::dvec3(0, 1, 0));
    else if (name == "Zrotation") q = q * glm::angleAxis(v, glm::dvec3(0, 0, 1));
  }
  return q;
}

}  // namespace fba::player
