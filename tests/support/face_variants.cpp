#include "tests/support/face_variants.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <map>
#include <queue>
#include <unordered_map>

#include <glm/geometric.hpp>

namespace fba {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Deterministic across standard libraries (std::uniform_real_distribution is not).
struct Rng {
  std::uint64_t state;
  explicit Rng(std::uint64_t seed) : state(seed ^ 0x9E3779B97F4A7C15ull) {}
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
};

bool is_rigid(const Mesh& m) { return m.role != MeshRole::kSkin; }

struct Bbox {
  glm::dvec3 lo{1e300}, hi{-1e300};
  void add(const glm::vec3& p) {
    lo = glm::min(lo, glm::dvec3(p));
    hi = glm::max(hi, glm::dvec3(p));
  }
  bool valid() const { return lo.x <= hi.x; }
};

Bbox skin_bbox(const Face& f) {
  Bbox b;
  for (const Mesh& m : f.meshes)
    if (m.role == MeshRole::kSkin)
      for (const glm::vec3& p : m.positions) b.add(p);
  return b;
}

// The random smooth map: affine scale about the centre plus Gaussian bumps.
struct ShapeField {
  glm::dvec3 centre{0.0};
  glm::dvec3 scale{1.0};
  std::vector<glm::dvec3> bump_centre;
  std::vector<glm::dvec3> bump_vector;
  double inv_two_sigma2 = 0.0;

  glm::dvec3 affine(const glm::dvec3& p) const { return centre + scale * (p - centre); }
  glm::dvec3 bumps(const glm::dvec3& p) const {
    glm::dvec3 d(0.0);
    for (size_t k = 0; k < bump_centre.size(); ++k) {
      const glm::dvec3 r = p - bump_centre[k];
      d += bump_vector[k] * std::exp(-glm::dot(r, r) * inv_two_sigma2);
    }
    return d;
  }
  glm::dvec3 operator()(const glm::dvec3& p) const { return affine(p) + bumps(p); }
};

void refresh_fp_positions(Face* f) {
  for (auto& fp : f->fps)
    if (fp && fp->mesh >= 0 && fp->mesh < static_cast<int>(f->meshes.size()) && fp->vertex >= 0 &&
        fp->vertex < static_cast<int>(f->meshes[fp->mesh].positions.size()))
      fp->position = f->meshes[fp->mesh].positions[fp->vertex];
}

// ---- decimation -------------------------------------------------------------

struct PosKey {
  float x, y, z;
  bool operator==(const PosKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PosKeyHash {
  size_t operator()(const PosKey& k) const {
    std::uint32_t a, b, c;
    std::memcpy(&a, &k.x, 4);
    std::memcpy(&b, &k.y, 4);
    std::memcpy(&c, &k.z, 4);
    return (static_cast<size_t>(a) * 73856093u) ^ (static_cast<size_t>(b) * 19349663u) ^
           (static_cast<size_t>(c) * 83492791u);
  }
};

class Decimator {
 public:
  Decimator(Mesh* mesh, const std::vector<bool>& locked) : m_(*mesh), locked_(locked) {
    const size_t n = m_.positions.size();
    vtris_.resize(n);
    alive_v_.assign(n, false);
    tri_alive_.assign(m_.triangles.size(), true);
    for (size_t t = 0; t < m_.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        vtris_[m_.triangles[t][k]].push_back(static_cast<std::uint32_t>(t));
        alive_v_[m_.triangles[t][k]] = true;
      }
    alive_count_ = static_cast<int>(std::count(alive_v_.begin(), alive_v_.end(), true));
    // Quadric of each vertex: the sum of the area-weighted planes of its triangles.
    quadric_.assign(n, Quadric{});
    for (const glm::uvec3& t : m_.triangles) {
      const glm::dvec3 a(m_.positions[t.x]), b(m_.positions[t.y]), c(m_.positions[t.z]);
      const glm::dvec3 cr = glm::cross(b - a, c - a);
      const double len = glm::length(cr);
      if (len <= 0) continue;
      const glm::dvec3 nrm = cr / len;
      const double d = -glm::dot(nrm, a);
      Quadric q;
      q.add_plane(nrm, d, 0.5 * len);
      for (int k = 0; k < 3; ++k) quadric_[t[k]] += q;
    }
  }

  int alive() const { return alive_count_; }

  // Collapses until at most `target` used vertices remain. Returns true when reached.
  bool run(int target) {
    // Entries whose edge vanished are skipped, stale costs re-queued. A rejected
    // collapse can become valid after its neighbours change: retry in a few passes.
    for (int pass = 0; pass < 4 && alive_count_ > target; ++pass) {
      const int before = alive_count_;
      for (std::uint32_t t = 0; t < m_.triangles.size(); ++t) {
        if (!tri_alive_[t]) continue;
        for (int k = 0; k < 3; ++k) push_pair(m_.triangles[t][k], m_.triangles[t][(k + 1) % 3]);
      }
      while (alive_count_ > target && !queue_.empty()) {
        const Candidate c = queue_.top();
        queue_.pop();
        if (!alive_v_[c.u] || !alive_v_[c.v]) continue;
        // Quadrics grow as vertices merge: a stale entry goes back with its new cost.
        const double now = cost(c.u, c.v);
        if (now > c.cost * (1 + 1e-9) + 1e-300) {
          queue_.push({now, c.u, c.v});
          continue;
        }
        try_collapse(c.u, c.v);
      }
      queue_ = {};
      if (alive_count_ == before) break;
    }
    return alive_count_ <= target;
  }

  // Rebuilds the mesh without dead triangles / unused vertices; remap[v] = new index or -1.
  std::vector<int> compact() {
    std::vector<int> remap(m_.positions.size(), -1);
    int next = 0;
    for (size_t v = 0; v < m_.positions.size(); ++v)
      if (alive_v_[v]) remap[v] = next++;
    std::vector<glm::vec3> pos(next);
    std::vector<glm::vec2> uv(m_.uvs.empty() ? 0 : next);
    for (size_t v = 0; v < m_.positions.size(); ++v) {
      if (remap[v] < 0) continue;
      pos[remap[v]] = m_.positions[v];
      if (!uv.empty()) uv[remap[v]] = m_.uvs[v];
    }
    std::vector<glm::uvec3> tris;
    for (size_t t = 0; t < m_.triangles.size(); ++t) {
      if (!tri_alive_[t]) continue;
      const glm::uvec3& tr = m_.triangles[t];
      tris.emplace_back(remap[tr.x], remap[tr.y], remap[tr.z]);
    }
    m_.positions = std::move(pos);
    m_.uvs = std::move(uv);
    m_.triangles = std::move(tris);
    compute_normals(m_);
    return remap;
  }

 private:
  // Symmetric 4x4 quadric (10 coefficients): error of point p = Σ area·(n·p + d)².
  struct Quadric {
    double q[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};  // aa ab ac ad bb bc bd cc cd dd
    void add_plane(const glm::dvec3& n, double d, double w) {
      const double a = n.x, b = n.y, c = n.z;
      const double v[10] = {a * a, a * b, a * c, a * d, b * b, b * c, b * d, c * c, c * d, d * d};
      for (int i = 0; i < 10; ++i) q[i] += w * v[i];
    }
    Quadric& operator+=(const Quadric& o) {
      for (int i = 0; i < 10; ++i) q[i] += o.q[i];
      return *this;
    }
    double error(const glm::dvec3& p) const {
      const double x = p.x, y = p.y, z = p.z;
      return q[0] * x * x + 2 * q[1] * x * y + 2 * q[2] * x * z + 2 * q[3] * x + q[4] * y * y + 2 * q[5] * y * z +
             2 * q[6] * y + q[7] * z * z + 2 * q[8] * z + q[9];
    }
  };

  struct Candidate {
    double cost;
    std::uint32_t u, v;  // collapse u onto v
    bool operator<(const Candidate& o) const { return cost > o.cost; }  // min-heap
  };

  double length2(std::uint32_t a, std::uint32_t b) const {
    const glm::dvec3 d = glm::dvec3(m_.positions[a]) - glm::dvec3(m_.positions[b]);
    return glm::dot(d, d);
  }

  // Quadric error of moving u onto v, plus a tiny length term that orders the
  // collapses of flat regions (zero quadric error) shortest first.
  double cost(std::uint32_t u, std::uint32_t v) const {
    Quadric q = quadric_[u];
    q += quadric_[v];
    return std::max(0.0, q.error(glm::dvec3(m_.positions[v]))) + 1e-6 * length2(u, v);
  }

  void push_pair(std::uint32_t a, std::uint32_t b) {
    if (!locked_[a]) queue_.push({cost(a, b), a, b});
    if (!locked_[b]) queue_.push({cost(b, a), b, a});
  }

  // Alive triangles containing both a and b.
  int shared_tris(std::uint32_t a, std::uint32_t b, std::uint32_t* third = nullptr, int max_third = 0) const {
    int n = 0;
    for (std::uint32_t t : vtris_[a]) {
      if (!tri_alive_[t]) continue;
      const glm::uvec3& tr = m_.triangles[t];
      if (tr.x != b && tr.y != b && tr.z != b) continue;
      if (third && n < max_third) third[n] = tr.x != a && tr.x != b ? tr.x : (tr.y != a && tr.y != b ? tr.y : tr.z);
      ++n;
    }
    return n;
  }

  void neighbours(std::uint32_t a, std::vector<std::uint32_t>* out) const {
    out->clear();
    for (std::uint32_t t : vtris_[a]) {
      if (!tri_alive_[t]) continue;
      for (int k = 0; k < 3; ++k)
        if (m_.triangles[t][k] != a) out->push_back(m_.triangles[t][k]);
    }
    std::sort(out->begin(), out->end());
    out->erase(std::unique(out->begin(), out->end()), out->end());
  }

  bool is_boundary_vertex(std::uint32_t a, const std::vector<std::uint32_t>& nbrs) const {
    for (std::uint32_t b : nbrs)
      if (shared_tris(a, b) == 1) return true;
    return false;
  }

  bool try_collapse(std::uint32_t u, std::uint32_t v) {
    if (locked_[u]) return false;
    std::uint32_t third[2];
    const int shared = shared_tris(u, v, third, 2);
    if (shared == 0 || shared > 2) return false;
    neighbours(u, &nu_);
    neighbours(v, &nv_);
    // Link condition: the common neighbours are exactly the opposite vertices.
    common_.clear();
    std::set_intersection(nu_.begin(), nu_.end(), nv_.begin(), nv_.end(), std::back_inserter(common_));
    if (static_cast<int>(common_.size()) != shared) return false;
    for (int k = 0; k < shared; ++k)
      if (!std::binary_search(common_.begin(), common_.end(), third[k])) return false;
    const bool u_boundary = is_boundary_vertex(u, nu_);
    if (u_boundary) {
      // A boundary vertex may only slide along its boundary edge, and never
      // close a 3-edge hole or strip a lone triangle.
      if (shared != 1) return false;
      const std::uint32_t w = third[0];
      if (shared_tris(u, w) == 1 && shared_tris(v, w) == 1) return false;
    } else if (shared != 2) {
      return false;
    }
    // No flipped or degenerate triangle.
    const glm::dvec3 pv(m_.positions[v]);
    for (std::uint32_t t : vtris_[u]) {
      if (!tri_alive_[t]) continue;
      const glm::uvec3& tr = m_.triangles[t];
      if (tr.x == v || tr.y == v || tr.z == v) continue;
      glm::dvec3 p[3], q[3];
      for (int k = 0; k < 3; ++k) {
        p[k] = glm::dvec3(m_.positions[tr[k]]);
        q[k] = tr[k] == u ? pv : p[k];
      }
      const glm::dvec3 n0 = glm::cross(p[1] - p[0], p[2] - p[0]);
      const glm::dvec3 n1 = glm::cross(q[1] - q[0], q[2] - q[0]);
      const double l0 = glm::length(n0), l1 = glm::length(n1);
      if (l1 <= 1e-12 * (l0 + 1e-30) || l1 == 0.0) return false;
      if (glm::dot(n0, n1) < 0.5 * l0 * l1) return false;  // turns by more than 60 degrees
      // Reject slivers: smallest angle proxy (area vs longest edge squared).
      double longest = 0;
      for (int k = 0; k < 3; ++k) longest = std::max(longest, glm::dot(q[(k + 1) % 3] - q[k], q[(k + 1) % 3] - q[k]));
      if (l1 < 0.05 * longest) return false;
    }
    // Collapse.
    for (std::uint32_t t : vtris_[u]) {
      if (!tri_alive_[t]) continue;
      glm::uvec3& tr = m_.triangles[t];
      if (tr.x == v || tr.y == v || tr.z == v) {
        tri_alive_[t] = false;
        continue;
      }
      for (int k = 0; k < 3; ++k)
        if (tr[k] == u) tr[k] = v;
      vtris_[v].push_back(t);
    }
    vtris_[u].clear();
    quadric_[v] += quadric_[u];
    alive_v_[u] = false;
    --alive_count_;
    neighbours(v, &nv_);
    for (std::uint32_t w : nv_) push_pair(v, w);
    return true;
  }

  Mesh& m_;
  const std::vector<bool>& locked_;
  std::vector<std::vector<std::uint32_t>> vtris_;
  std::vector<bool> alive_v_;
  std::vector<bool> tri_alive_;
  int alive_count_ = 0;
  std::priority_queue<Candidate> queue_;
  std::vector<std::uint32_t> nu_, nv_, common_;
  std::vector<Quadric> quadric_;
};

// Vertices that must survive decimation: FP vertices and every vertex that
// shares its position with another (UV seams: collapsing one side would crack).
std::vector<bool> locked_vertices(const Face& f, int mesh_index) {
  const Mesh& m = f.meshes[mesh_index];
  std::vector<bool> locked(m.positions.size(), false);
  std::unordered_map<PosKey, int, PosKeyHash> seen;
  seen.reserve(m.positions.size() * 2);
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const PosKey k{m.positions[v].x, m.positions[v].y, m.positions[v].z};
    auto [it, inserted] = seen.emplace(k, static_cast<int>(v));
    if (!inserted) {
      locked[v] = true;
      locked[it->second] = true;
    }
  }
  for (const auto& fp : f.fps)
    if (fp && fp->mesh == mesh_index && fp->vertex >= 0 && fp->vertex < static_cast<int>(locked.size()))
      locked[fp->vertex] = true;
  return locked;
}

// ---- subdivision ------------------------------------------------------------

void subdivide_mesh(Mesh* m) {
  const std::uint32_t n = static_cast<std::uint32_t>(m->positions.size());
  struct EdgeInfo {
    std::uint32_t mid = 0;
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, EdgeInfo> edges;
  auto key = [](std::uint32_t a, std::uint32_t b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
  for (const glm::uvec3& t : m->triangles)
    for (int k = 0; k < 3; ++k) edges[key(t[k], t[(k + 1) % 3])];
  std::vector<glm::vec3> pos = m->positions;
  std::vector<glm::vec2> uv = m->uvs;
  const bool has_uv = uv.size() == n;
  for (auto& [k, e] : edges) {
    const glm::dvec3 a(m->positions[k.first]), b(m->positions[k.second]);
    const glm::dvec3 p = 0.5 * (a + b);  // linear: the surface does not change
    e.mid = static_cast<std::uint32_t>(pos.size());
    pos.push_back(glm::vec3(p));
    if (has_uv) uv.push_back(0.5f * (m->uvs[k.first] + m->uvs[k.second]));
  }
  std::vector<glm::uvec3> tris;
  tris.reserve(m->triangles.size() * 4);
  for (const glm::uvec3& t : m->triangles) {
    const std::uint32_t ab = edges[key(t.x, t.y)].mid, bc = edges[key(t.y, t.z)].mid,
                        ca = edges[key(t.z, t.x)].mid;
    tris.emplace_back(t.x, ab, ca);
    tris.emplace_back(t.y, bc, ab);
    tris.emplace_back(t.z, ca, bc);
    tris.emplace_back(ab, bc, ca);
  }
  m->positions = std::move(pos);
  if (has_uv) m->uvs = std::move(uv);
  m->triangles = std::move(tris);
  compute_normals(*m);
}

}  // namespace

VertexClass vertex_class_of(int skin_vertices) {
  if (skin_vertices < 1000) return VertexClass::kUnder1000;
  if (skin_vertices <= 4000) return VertexClass::k1000To4000;
  return VertexClass::kOver4000;
}

const char* to_string(VertexClass c) {
  switch (c) {
    case VertexClass::kUnder1000: return "<1000";
    case VertexClass::k1000To4000: return "1000-4000";
    case VertexClass::kOver4000: return ">4000";
  }
  return "?";
}

int skin_vertex_count(const Face& face) {
  int n = 0;
  for (const Mesh& m : face.meshes)
    if (m.role == MeshRole::kSkin) n += static_cast<int>(m.positions.size());
  return n;
}

Status deform_face(const Face& in, std::uint64_t seed, const ShapeChangeOptions& o, Face* out) {
  const Bbox box = skin_bbox(in);
  if (!box.valid()) return Status::error(Errc::kInvalidMesh, "face '" + in.name + "': no skin vertex to deform");
  const double diag = glm::length(box.hi - box.lo);
  Rng rng(seed);
  ShapeField field;
  field.centre = 0.5 * (box.lo + box.hi);
  for (int a = 0; a < 3; ++a) field.scale[a] = 1.0 + rng.uniform(-o.scale_range, o.scale_range);
  const double sigma = o.bump_width * diag;
  field.inv_two_sigma2 = 1.0 / (2.0 * sigma * sigma);
  // Bump centres on random skin vertices, so every bump touches the face.
  std::vector<const glm::vec3*> skin;
  for (const Mesh& m : in.meshes)
    if (m.role == MeshRole::kSkin)
      for (const glm::vec3& p : m.positions) skin.push_back(&p);
  for (int k = 0; k < o.bumps; ++k) {
    const size_t i = static_cast<size_t>(rng.uniform() * skin.size()) % skin.size();
    field.bump_centre.push_back(glm::dvec3(*skin[i]));
    // Uniform direction on the sphere, magnitude in [0.3, 1] x amplitude.
    const double z = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * kPi);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const glm::dvec3 dir(r * std::cos(phi), r * std::sin(phi), z);
    field.bump_vector.push_back(dir * (rng.uniform(0.3, 1.0) * o.bump_amplitude * diag));
  }

  *out = in;
  for (Mesh& m : out->meshes) {
    if (m.positions.empty()) continue;
    if (!is_rigid(m)) {
      for (glm::vec3& p : m.positions) p = glm::vec3(field(glm::dvec3(p)));
    } else {
      glm::dvec3 c(0.0);
      for (const glm::vec3& p : m.positions) c += glm::dvec3(p);
      c /= static_cast<double>(m.positions.size());
      const glm::dvec3 t = field.bumps(c);
      for (glm::vec3& p : m.positions) p = glm::vec3(field.affine(glm::dvec3(p)) + t);
    }
    compute_normals(m);
  }
  for (auto& fp : out->fps)
    if (fp && fp->mesh < 0) fp->position = glm::vec3(field(glm::dvec3(fp->position)));
  refresh_fp_positions(out);
  return Status::success();
}

Status decimate_skin(const Face& in, int target_vertices, Face* out, bool* reached) {
  *out = in;
  const int total = skin_vertex_count(in);
  if (total == 0) return Status::error(Errc::kInvalidMesh, "face '" + in.name + "': no skin mesh to decimate");
  bool all = true;
  for (size_t mi = 0; mi < out->meshes.size(); ++mi) {
    Mesh& m = out->meshes[mi];
    if (m.role != MeshRole::kSkin || m.positions.empty()) continue;
    const int share = static_cast<int>(std::floor(static_cast<double>(target_vertices) * m.positions.size() / total));
    const std::vector<bool> locked = locked_vertices(in, static_cast<int>(mi));
    Decimator d(&m, locked);
    all = d.run(share) && all;
    const std::vector<int> remap = d.compact();
    for (auto& fp : out->fps)
      if (fp && fp->mesh == static_cast<int>(mi) && fp->vertex >= 0) {
        const int nv = remap[fp->vertex];
        if (nv < 0) {
          // An FP vertex used by no triangle: keep the FP as an explicit position.
          fp->mesh = -1;
          fp->vertex = -1;
        } else {
          fp->vertex = nv;
        }
      }
  }
  refresh_fp_positions(out);
  if (reached) *reached = all && skin_vertex_count(*out) <= target_vertices;
  return Status::success();
}

Status subdivide_skin(const Face& in, Face* out) {
  *out = in;
  bool any = false;
  for (Mesh& m : out->meshes)
    if (m.role == MeshRole::kSkin && !m.triangles.empty()) {
      subdivide_mesh(&m);
      any = true;
    }
  if (!any) return Status::error(Errc::kInvalidMesh, "face '" + in.name + "': no skin mesh to subdivide");
  return Status::success();
}

Status remesh_to_class(const Face& in, VertexClass target, Face* out) {
  const int n = skin_vertex_count(in);
  if (n == 0) return Status::error(Errc::kInvalidMesh, "face '" + in.name + "': no skin vertex");
  const VertexClass now = vertex_class_of(n);
  if (now == target) {
    *out = in;
    return Status::success();
  }
  const int bound = target == VertexClass::kUnder1000 ? 999 : (target == VertexClass::k1000To4000 ? 4000 : -1);
  if (static_cast<int>(target) < static_cast<int>(now)) {
    // Decimate: aim well inside the class so the variant is clearly in it.
    const int aim = target == VertexClass::kUnder1000 ? 850 : 3000;
    bool reached = false;
    if (Status s = decimate_skin(in, aim, out, &reached); !s) return s;
    const int got = skin_vertex_count(*out);
    if (got > bound)
      return Status::error(Errc::kInvalidMesh, "face '" + in.name + "': decimation stopped at " +
                                                   std::to_string(got) + " skin vertices, class " +
                                                   to_string(target) + " not reached");
    return Status::success();
  }
  // Subdivide until inside the class; if one level overshoots 4000 when aiming at
  // the middle class, decimate back.
  Face cur = in;
  for (int level = 0; level < 4 && static_cast<int>(vertex_class_of(skin_vertex_count(cur))) < static_cast<int>(target); ++level) {
    Face next;
    if (Status s = subdivide_skin(cur, &next); !s) return s;
    cur = std::move(next);
  }
  if (target == VertexClass::k1000To4000 && skin_vertex_count(cur) > 4000) {
    bool reached = false;
    if (Status s = decimate_skin(cur, 3000, out, &reached); !s) return s;
  } else {
    *out = std::move(cur);
  }
  if (vertex_class_of(skin_vertex_count(*out)) != target)
    return Status::error(Errc::kInvalidMesh, "face '" + in.name + "': could not remesh into class " +
                                                 std::string(to_string(target)));
  return Status::success();
}

Status make_face_variants(const Face& base, int per_class, std::uint64_t seed, const ShapeChangeOptions& options,
                          std::vector<FaceVariant>* out) {
  for (int c = 0; c < kNumVertexClasses; ++c) {
    const VertexClass cls = static_cast<VertexClass>(c);
    Face remeshed;
    if (Status s = remesh_to_class(base, cls, &remeshed); !s) return s;
    for (int k = 0; k < per_class; ++k) {
      FaceVariant v;
      v.base = base.name;
      v.vertex_class = cls;
      if (k == 0) {
        v.seed = 0;
        v.face = remeshed;
      } else {
        v.seed = seed * 1000 + static_cast<std::uint64_t>(c) * 100 + static_cast<std::uint64_t>(k);
        if (Status s = deform_face(remeshed, v.seed, options, &v.face); !s) return s;
      }
      v.name = base.name + "/" + to_string(cls) + "/" + std::to_string(k) + " seed " + std::to_string(v.seed);
      v.face.name = v.name;
      out->push_back(std::move(v));
    }
  }
  return Status::success();
}

}  // namespace fba
