// Based on: see body_makehuman.h. The re-pose is a forward-kinematics pass
// over MakeHuman's bones with world-space delta rotations (a bone's rest
// geometry x maps to p'(head) + W (x - p(head))), then linear blend skinning of
// every base-mesh vertex with MakeHuman's weights.
#include "player/io/body_makehuman.h"

#include <algorithm>
#include <deque>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <nlohmann/json.hpp>

#include "fba/body/hanim.h"

namespace fba::player {
namespace {

using dvec3 = glm::dvec3;
using dquat = glm::dquat;
using dmat3 = glm::dmat3;

struct MapEntry {
  const char* bone;
  const char* joint;
  bool centre;  // the joint centre is the mean of the heads of its centre bones
};

// Written for this project from the MakeHuman bone names (README) and the
// H-Anim joints they sit at: the root and pelvis bones make the pelvis
// (sacroiliac); 5 spine + 3 neck bones take 9 of H-Anim's 25 spine joints at
// the matching heights; MakeHuman's finger1 is the thumb, metacarpal1..4 the
// index..pinky carpometacarpal joints (H-Anim X0); all toes meet at
// l/r_metatarsal.
const std::vector<MapEntry>& map_entries() {
  static const std::vector<MapEntry> kMap = [] {
    std::vector<MapEntry> m = {
        {"spine05", "sacroiliac", true},  {"root", "sacroiliac", false},
        {"spine05", "vl5", true},         {"spine04", "vl3", true},
        {"spine03", "vl1", true},         {"spine02", "vt10", true},
        {"spine01", "vt6", true},         {"neck01", "vc7", true},
        {"neck02", "vc4", true},          {"neck03", "vc2", true},
        {"head", "skullbase", true},
    };
    static const char* const kSides[2][2] = {{".L", "l_"}, {".R", "r_"}};
    static std::deque<std::string> names;  // keeps the composed strings alive (stable addresses)
    auto add = [&](const std::string& bone, const std::string& joint, bool centre) {
      names.push_back(bone);
      const char* b = names.back().c_str();
      names.push_back(joint);
      m.push_back({b, names.back().c_str(), centre});
    };
    for (const auto& s : kSides) {
      const std::string sb = s[0], sj = s[1];
      add("pelvis" + sb, "sacroiliac", false);
      add("eye" + sb, sj + "eyeball_joint", true);
      add("clavicle" + sb, sj + "sternoclavicular", true);
      add("shoulder01" + sb, sj + "acromioclavicular", true);
      add("upperarm01" + sb, sj + "shoulder", true);
      add("lowerarm01" + sb, sj + "elbow", true);
      add("wrist" + sb, sj + "wrist", true);
      const char* fingers[5] = {"thumb", "index", "middle", "ring", "pinky"};
      for (int f = 1; f <= 5; ++f) {
        const std::string fj = sj + fingers[f - 1];
        if (f > 1) add("metacarpal" + std::to_string(f - 1) + sb, fj + "0", true);
        for (int k = 1; k <= 3; ++k) add("finger" + std::to_string(f) + "-" + std::to_string(k) + sb, fj + std::to_string(k), true);
      }
      add("upperleg01" + sb, sj + "hip", true);
      add("lowerleg01" + sb, sj + "knee", true);
      add("foot" + sb, sj + "ankle", true);
      for (int t = 1; t <= 5; ++t) add("toe" + std::to_string(t) + "-1" + sb, sj + "metatarsal", true);
    }
    return m;
  }();
  return kMap;
}

Status read_text(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::error(Errc::kIoError, path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return Status::success();
}

struct Obj {
  std::vector<dvec3> v;
  std::map<std::string, std::vector<std::vector<int>>> groups;  // group -> faces (0-based vertex ids)
};

Status read_obj(const std::string& path, Obj* obj) {
  std::string text;
  if (Status s = read_text(path, &text); !s.ok()) return s;
  std::istringstream in(text);
  std::string line, group = "default";
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.size() < 2) continue;
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      dvec3 p;
      if (!(ls >> p.x >> p.y >> p.z)) return Status::error(Errc::kSyntax, path + ":" + std::to_string(line_no) + ": bad vertex");
      obj->v.push_back(p);
    } else if (tag == "g") {
      ls >> group;
    } else if (tag == "f") {
      std::vector<int> f;
      std::string tok;
      while (ls >> tok) {
        const int id = std::atoi(tok.c_str());
        if (id <= 0 || id > static_cast<int>(obj->v.size()))
          return Status::error(Errc::kSyntax, path + ":" + std::to_string(line_no) + ": bad face index");
        f.push_back(id - 1);
      }
      if (f.size() >= 3) obj->groups[group].push_back(std::move(f));
    }
  }
  return Status::success();
}

struct Bone {
  std::string name;
  int parent = -1;
  dvec3 head{0.0}, tail{0.0};
};

dquat from_to(dvec3 a, dvec3 b) {
  a = glm::normalize(a);
  b = glm::normalize(b);
  const double c = glm::dot(a, b);
  if (c > 1.0 - 1e-12) return dquat(1, 0, 0, 0);
  if (c < -1.0 + 1e-12) {  // opposite: half a turn about any perpendicular axis
    dvec3 p = glm::cross(a, dvec3(1, 0, 0));
    if (glm::dot(p, p) < 1e-6) p = glm::cross(a, dvec3(0, 1, 0));
    return glm::angleAxis(3.14159265358979323846, glm::normalize(p));
  }
  return glm::angleAxis(std::acos(c), glm::normalize(glm::cross(a, b)));
}

// The rotation that takes the orthonormal frame (a, b) onto (ta, tb) (b, tb
// orthogonalised against a, ta first).
dquat frame_align(dvec3 a, dvec3 b, dvec3 ta, dvec3 tb) {
  auto frame = [](dvec3 x, dvec3 y) {
    x = glm::normalize(x);
    y = glm::normalize(y - x * glm::dot(x, y));
    return dmat3(x, y, glm::cross(x, y));
  };
  return glm::quat_cast(frame(ta, tb) * glm::transpose(frame(a, b)));
}

// Twist of q about unit axis a (q = swing * twist).
dquat twist_about(const dquat& q, dvec3 a) {
  const dvec3 v(q.x, q.y, q.z);
  const dvec3 p = a * glm::dot(v, a);
  dquat t(q.w, p.x, p.y, p.z);
  const double n = std::sqrt(t.w * t.w + glm::dot(p, p));
  if (n < 1e-12) return dquat(1, 0, 0, 0);
  return dquat(t.w / n, t.x / n, t.y / n, t.z / n);
}

dquat scale_angle(const dquat& q, double f) {
  const double angle = glm::angle(q);
  if (angle < 1e-12) return dquat(1, 0, 0, 0);
  return glm::angleAxis(angle * f, glm::axis(q));
}

dvec3 hanim_dir(const char* from, const char* to) {
  return glm::normalize(dvec3(hanim_joint(find_hanim_joint(to)).centre - hanim_joint(find_hanim_joint(from)).centre));
}

}  // namespace

const std::vector<std::pair<const char*, const char*>>& makehuman_bone_map() {
  static const std::vector<std::pair<const char*, const char*>> kPairs = [] {
    std::vector<std::pair<const char*, const char*>> p;
    for (const auto& e : map_entries()) p.emplace_back(e.bone, e.joint);
    return p;
  }();
  return kPairs;
}

Status import_makehuman(const std::string& dir, Body* body, std::vector<std::string>* notes) {
  const std::string obj_path = dir + "/base.obj", skel_path = dir + "/default.mhskel",
                    weights_path = dir + "/default_weights.mhw";
  Obj obj;
  if (Status s = read_obj(obj_path, &obj); !s.ok()) return s;
  const std::size_t nv = obj.v.size();

  // Skeleton.
  std::string text;
  if (Status s = read_text(skel_path, &text); !s.ok()) return s;
  std::vector<Bone> bones;
  std::map<std::string, int> bone_index;
  try {
    const auto skel = nlohmann::json::parse(text);
    const auto& joints = skel.at("joints");
    auto joint_pos = [&](const std::string& name) {
      dvec3 sum(0.0);
      const auto& ids = joints.at(name);
      for (const auto& id : ids) sum += obj.v.at(id.get<std::size_t>());
      return sum / static_cast<double>(std::max<std::size_t>(ids.size(), 1));
    };
    for (const auto& [name, b] : skel.at("bones").items()) {
      Bone bone;
      bone.name = name;
      bone.head = joint_pos(b.at("head").get<std::string>());
      bone.tail = joint_pos(b.at("tail").get<std::string>());
      bone_index[name] = static_cast<int>(bones.size());
      bones.push_back(bone);
    }
    for (const auto& [name, b] : skel.at("bones").items()) {
      if (b.at("parent").is_null()) continue;
      const auto it = bone_index.find(b.at("parent").get<std::string>());
      if (it == bone_index.end()) return Status::error(Errc::kSyntax, skel_path + ": bone '" + name + "': unknown parent");
      bones[static_cast<std::size_t>(bone_index[name])].parent = it->second;
    }
  } catch (const std::exception& e) {
    return Status::error(Errc::kSyntax, skel_path + ": " + e.what());
  }
  // Bones in parent-first order.
  std::vector<int> order;
  {
    std::vector<int> depth(bones.size(), 0);
    for (std::size_t i = 0; i < bones.size(); ++i)
      for (int p = bones[i].parent; p >= 0; p = bones[static_cast<std::size_t>(p)].parent) ++depth[i];
    for (std::size_t i = 0; i < bones.size(); ++i) order.push_back(static_cast<int>(i));
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth[static_cast<std::size_t>(a)] < depth[static_cast<std::size_t>(b)]; });
  }
  auto bone = [&](const std::string& name) -> int {
    const auto it = bone_index.find(name);
    return it == bone_index.end() ? -1 : it->second;
  };
  for (const auto& e : map_entries())
    if (bone(e.bone) < 0) return Status::error(Errc::kInvalidMesh, skel_path + ": no bone '" + std::string(e.bone) + "'");

  // Weights: per vertex (bone, weight), normalised.
  if (Status s = read_text(weights_path, &text); !s.ok()) return s;
  std::vector<std::vector<std::pair<int, double>>> vw(nv);
  try {
    const auto w = nlohmann::json::parse(text);
    for (const auto& [name, list] : w.at("weights").items()) {
      const int b = bone(name);
      if (b < 0) return Status::error(Errc::kSyntax, weights_path + ": unknown bone '" + name + "'");
      for (const auto& pair : list) {
        const std::size_t v = pair.at(0).get<std::size_t>();
        if (v >= nv) return Status::error(Errc::kSyntax, weights_path + ": bone '" + name + "': vertex out of range");
        vw[v].emplace_back(b, pair.at(1).get<double>());
      }
    }
  } catch (const std::exception& e) {
    return Status::error(Errc::kSyntax, weights_path + ": " + e.what());
  }
  for (auto& list : vw) {
    double sum = 0.0;
    for (const auto& p : list) sum += p.second;
    if (sum > 0.0)
      for (auto& p : list) p.second /= sum;
  }

  // ---- Re-pose: world delta rotation per bone (identity = unchanged), FK, LBS.
  const std::size_t nb = bones.size();
  std::vector<dquat> override_rot(nb, dquat(1, 0, 0, 0));
  std::vector<bool> has_override(nb, false);
  auto set_rot = [&](int b, const dquat& q) {
    override_rot[static_cast<std::size_t>(b)] = q;
    has_override[static_cast<std::size_t>(b)] = true;
  };
  std::vector<dquat> world(nb);
  std::vector<dvec3> head(nb);
  auto run_fk = [&] {
    for (int i : order) {
      const auto ui = static_cast<std::size_t>(i);
      const int p = bones[ui].parent;
      if (p < 0) {
        world[ui] = has_override[ui] ? override_rot[ui] : dquat(1, 0, 0, 0);
        head[ui] = bones[ui].head;
      } else {
        const auto up = static_cast<std::size_t>(p);
        world[ui] = has_override[ui] ? override_rot[ui] : world[up];
        head[ui] = head[up] + world[up] * (bones[ui].head - bones[up].head);
      }
    }
  };
  auto skin_vertex = [&](std::size_t v) {
    if (vw[v].empty()) return obj.v[v];
    dvec3 acc(0.0);
    for (const auto& [b, w] : vw[v]) {
      const auto ub = static_cast<std::size_t>(b);
      acc += w * (head[ub] + world[ub] * (obj.v[v] - bones[ub].head));
    }
    return acc;
  };

  // Legs: remove the sideways spread of thigh and shank, keep the foot's rest orientation.
  const char* sides[2] = {".L", ".R"};
  const char* jsides[2] = {"l_", "r_"};
  for (int s = 0; s < 2; ++s) {
    const std::string sb = sides[s], sj = jsides[s];
    const int hip = bone("upperleg01" + sb), knee = bone("lowerleg01" + sb), foot = bone("foot" + sb);
    const dvec3 h = bones[static_cast<std::size_t>(hip)].head, k = bones[static_cast<std::size_t>(knee)].head,
                a = bones[static_cast<std::size_t>(foot)].head;
    auto despread = [&](dvec3 d, const char* from, const char* to) {
      const dvec3 t = hanim_dir((sj + from).c_str(), (sj + to).c_str());
      d = glm::normalize(d);
      return glm::normalize(dvec3(t.x / -t.y * -d.y, d.y, d.z));
    };
    const dquat rh = from_to(k - h, despread(k - h, "hip", "knee"));
    set_rot(hip, rh);
    const dvec3 shank = rh * (a - k);
    set_rot(knee, from_to(shank, despread(shank, "knee", "ankle")) * rh);
    set_rot(foot, dquat(1, 0, 0, 0));
  }

  // Arms, for a given abduction (degrees; + = out for both sides).
  auto pose_arms = [&](double abduct_deg) {
    for (int s = 0; s < 2; ++s) {
      const std::string sb = sides[s], sj = jsides[s];
      const double sign = s == 0 ? 1.0 : -1.0;  // left arm out = +Z rotation, right = -Z
      const dquat out = glm::angleAxis(glm::radians(abduct_deg) * sign, dvec3(0, 0, 1));
      const int sh = bone("upperarm01" + sb), el = bone("lowerarm01" + sb), el2 = bone("lowerarm02" + sb),
                wr = bone("wrist" + sb);
      auto hd = [&](const std::string& n) { return bones[static_cast<std::size_t>(bone(n + sb))].head; };
      const dvec3 u = hd("lowerarm01") - hd("upperarm01"), f = hd("wrist") - hd("lowerarm01");
      const dvec3 d_up = out * hanim_dir((sj + "shoulder").c_str(), (sj + "elbow").c_str());
      const dvec3 d_fo = out * hanim_dir((sj + "elbow").c_str(), (sj + "wrist").c_str());
      const dvec3 d_ha = out * hanim_dir((sj + "wrist").c_str(), (sj + "middle1").c_str());
      const dvec3 k_t = out * hanim_dir((sj + "pinky1").c_str(), (sj + "index1").c_str());
      // Upper arm: along d_up, the elbow hinge (u x f: forearm forward) onto -X.
      const dquat rs = frame_align(u, glm::cross(u, f), d_up, out * dvec3(-1, 0, 0));
      // Forearm straightened onto d_fo.
      const dquat re = from_to(rs * f, d_fo) * rs;
      // Hand: middle knuckle direction onto d_ha, knuckle row (pinky -> index) onto k_t.
      const dvec3 hand = re * (hd("finger3-1") - hd("wrist")), row = re * (hd("finger2-1") - hd("finger5-1"));
      const dquat h = frame_align(hand, row, d_ha, k_t);
      const dquat tw = twist_about(h, glm::normalize(d_fo));
      const dquat swing = h * glm::inverse(tw);
      set_rot(sh, rs);
      set_rot(el, scale_angle(tw, 0.5) * re);
      set_rot(el2, tw * re);
      set_rot(wr, swing * tw * re);
      if (abduct_deg == 0.0 && s == 0 && notes)
        notes->push_back("left arm: upper arm turned " + std::to_string(glm::degrees(glm::angle(rs))) +
                         " deg, forearm " + std::to_string(glm::degrees(glm::angle(re * glm::inverse(rs)))) +
                         " deg, hand twist " + std::to_string(glm::degrees(glm::angle(tw))) + " deg about the forearm");
    }
  };

  // Classify vertices: hand (wrist and below) and thigh (upper legs) by dominant bone's chain.
  auto under = [&](int b, int ancestor) {
    for (int x = b; x >= 0; x = bones[static_cast<std::size_t>(x)].parent)
      if (x == ancestor) return true;
    return false;
  };
  auto dominant = [&](std::size_t v) {
    int best = -1;
    double w = 0.0;
    for (const auto& [b, ww] : vw[v])
      if (ww > w) w = ww, best = b;
    return best;
  };
  const auto& body_faces = obj.groups["body"];
  if (body_faces.empty()) return Status::error(Errc::kInvalidMesh, obj_path + ": no 'body' group");
  std::vector<bool> in_body(nv, false);
  for (const auto& f : body_faces)
    for (int v : f) in_body[static_cast<std::size_t>(v)] = true;
  double abduct = 0.0;
  for (; abduct <= 15.0; abduct += 1.0) {
    pose_arms(abduct);
    run_fk();
    // Left side: hand's innermost x vs the thigh's outermost x in the hand's height range.
    double hand_min_x = 1e9, hand_lo = 1e9, hand_hi = -1e9, thigh_max_x = -1e9;
    std::vector<dvec3> pos(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      if (!in_body[v]) continue;
      pos[v] = skin_vertex(v);
      const int d = dominant(v);
      if (d >= 0 && under(d, bone("wrist.L"))) {
        hand_min_x = std::min(hand_min_x, pos[v].x);
        hand_lo = std::min(hand_lo, pos[v].y);
        hand_hi = std::max(hand_hi, pos[v].y);
      }
    }
    for (std::size_t v = 0; v < nv; ++v) {
      if (!in_body[v] || pos[v].x <= 0.0 || pos[v].y < hand_lo || pos[v].y > hand_hi) continue;
      const int d = dominant(v);
      if (d >= 0 && (under(d, bone("upperleg01.L")) || under(d, bone("pelvis.L")) || bones[static_cast<std::size_t>(d)].name == "root"))
        thigh_max_x = std::max(thigh_max_x, pos[v].x);
    }
    if (hand_min_x - thigh_max_x >= 0.1) break;  // 1 cm, in decimetres
  }
  if (notes) notes->push_back("arms abducted " + std::to_string(static_cast<int>(abduct)) + " deg so that the hands clear the thighs by 1 cm");
  run_fk();

  // ---- Output: metres, soles on y = 0.
  std::vector<dvec3> posed(nv);
  double min_y = 1e9;
  for (std::size_t v = 0; v < nv; ++v) {
    posed[v] = skin_vertex(v);
    if (in_body[v]) min_y = std::min(min_y, posed[v].y);
  }
  auto to_body = [&](dvec3 p) { return glm::vec3((p - dvec3(0.0, min_y, 0.0)) * 0.1); };

  // Joints: H-Anim order (parents first), centre = mean of the centre bones' posed heads.
  body->joints.clear();
  body->bone_map.clear();
  std::vector<int> joint_of_hanim(kNumHanimJoints, -1);
  std::vector<dvec3> centre_sum(kNumHanimJoints, dvec3(0.0));
  std::vector<int> centre_n(kNumHanimJoints, 0);
  std::vector<bool> present(kNumHanimJoints, false);
  present[kHanimRoot] = true;
  for (const auto& e : map_entries()) {
    const int h = find_hanim_joint(e.joint);
    if (h < 0) return Status::error(Errc::kInvalidMesh, std::string("bone map: unknown joint ") + e.joint);
    present[static_cast<std::size_t>(h)] = true;
    if (e.centre) {
      centre_sum[static_cast<std::size_t>(h)] += head[static_cast<std::size_t>(bone(e.bone))];
      ++centre_n[static_cast<std::size_t>(h)];
    }
    body->bone_map.emplace_back(e.bone, e.joint);
  }
  centre_sum[kHanimRoot] = head[static_cast<std::size_t>(bone("spine05"))];
  centre_n[kHanimRoot] = 1;
  for (int h = 0; h < kNumHanimJoints; ++h) {
    if (!present[static_cast<std::size_t>(h)]) continue;
    BodyJoint j;
    j.name = hanim_joint(h).name;
    j.hanim = h;
    for (int p = hanim_joint(h).parent; p >= 0; p = hanim_joint(p).parent)
      if (joint_of_hanim[static_cast<std::size_t>(p)] >= 0) {
        j.parent = joint_of_hanim[static_cast<std::size_t>(p)];
        break;
      }
    j.centre = to_body(centre_sum[static_cast<std::size_t>(h)] / static_cast<double>(centre_n[static_cast<std::size_t>(h)]));
    joint_of_hanim[static_cast<std::size_t>(h)] = static_cast<int>(body->joints.size());
    body->joints.push_back(j);
  }
  // Bone -> body joint: mapped, else the nearest mapped ancestor's.
  std::vector<int> bone_joint(nb, -1);
  std::map<std::string, int> mapped;
  for (const auto& e : map_entries())
    if (!mapped.count(e.bone)) mapped[e.bone] = joint_of_hanim[static_cast<std::size_t>(find_hanim_joint(e.joint))];
  for (int i : order) {
    const auto ui = static_cast<std::size_t>(i);
    const auto it = mapped.find(bones[ui].name);
    if (it != mapped.end()) bone_joint[ui] = it->second;
    else bone_joint[ui] = bones[ui].parent >= 0 ? bone_joint[static_cast<std::size_t>(bones[ui].parent)] : 0;
  }

  // Meshes.
  struct GroupRole {
    const char* group;
    MeshRole role;
    const char* name;
  };
  const GroupRole groups[] = {{"body", MeshRole::kSkin, "skin"},
                              {"helper-l-eye", MeshRole::kEyeLeft, "eye_l"},
                              {"helper-r-eye", MeshRole::kEyeRight, "eye_r"},
                              {"helper-upper-teeth", MeshRole::kTeethUpper, "teeth_upper"},
                              {"helper-lower-teeth", MeshRole::kTeethLower, "teeth_lower"},
                              {"helper-tongue", MeshRole::kTongue, "tongue"}};
  body->meshes = Face{};
  body->meshes.name = "makehuman";
  body->skin.clear();
  // Nearest weighted body vertex, for vertices without weights.
  auto nearest_weighted = [&](std::size_t v) {
    std::size_t best = v;
    double bd = 1e18;
    for (std::size_t u = 0; u < nv; ++u) {
      if (!in_body[u] || vw[u].empty()) continue;
      const double d = glm::dot(obj.v[u] - obj.v[v], obj.v[u] - obj.v[v]);
      if (d < bd) bd = d, best = u;
    }
    return best;
  };
  int unweighted = 0;
  for (const auto& g : groups) {
    const auto it = obj.groups.find(g.group);
    if (it == obj.groups.end()) return Status::error(Errc::kInvalidMesh, obj_path + ": no group '" + g.group + "'");
    Mesh mesh;
    mesh.name = g.name;
    mesh.role = g.role;
    SkinWeights sw;
    std::map<int, std::uint32_t> remap;
    auto vid = [&](int v) {
      const auto r = remap.find(v);
      if (r != remap.end()) return r->second;
      const auto id = static_cast<std::uint32_t>(mesh.positions.size());
      remap[v] = id;
      mesh.positions.push_back(to_body(posed[static_cast<std::size_t>(v)]));
      // Joint weights: sum per joint, 4 largest, renormalised.
      std::size_t src = static_cast<std::size_t>(v);
      if (vw[src].empty()) {
        ++unweighted;
        src = nearest_weighted(src);
      }
      std::map<int, double> per_joint;
      for (const auto& [b, w] : vw[src]) per_joint[bone_joint[static_cast<std::size_t>(b)]] += w;
      std::vector<std::pair<double, int>> sorted;
      for (const auto& [j, w] : per_joint) sorted.emplace_back(w, j);
      std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
      sorted.resize(std::min<std::size_t>(sorted.size(), kMaxInfluences));
      double sum = 0.0;
      for (const auto& p : sorted) sum += p.first;
      std::array<std::uint16_t, kMaxInfluences> js{};
      glm::vec4 ws(0.0f);
      if (sum <= 0.0) {
        js[0] = static_cast<std::uint16_t>(joint_of_hanim[static_cast<std::size_t>(find_hanim_joint("skullbase"))]);
        ws[0] = 1.0f;
      } else {
        for (std::size_t k = 0; k < sorted.size(); ++k) {
          js[k] = static_cast<std::uint16_t>(sorted[k].second);
          ws[static_cast<int>(k)] = static_cast<float>(sorted[k].first / sum);
        }
        const float total = ws[0] + ws[1] + ws[2] + ws[3];
        ws /= total;
      }
      sw.joints.push_back(js);
      sw.weights.push_back(ws);
      return id;
    };
    for (const auto& f : it->second)
      for (std::size_t k = 1; k + 1 < f.size(); ++k)
        mesh.triangles.emplace_back(vid(f[0]), vid(f[k]), vid(f[k + 1]));
    compute_normals(mesh);
    body->meshes.meshes.push_back(std::move(mesh));
    body->skin.push_back(std::move(sw));
  }
  if (notes && unweighted > 0)
    notes->push_back(std::to_string(unweighted) + " vertices without MakeHuman weights copy the nearest weighted skin vertex");
  body->name = "makehuman";
  return check_body(body);
}

}  // namespace fba::player
