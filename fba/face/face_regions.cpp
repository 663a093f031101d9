#include "fba/face/face_regions.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

namespace fba {
namespace {

// A piecewise-linear curve y(x) through points sorted by x; flat beyond the ends.
double polyline_at(const std::vector<glm::dvec2>& pts, double x) {
  if (pts.empty()) return 0.0;
  if (x <= pts.front().x) return pts.front().y;
  if (x >= pts.back().x) return pts.back().y;
  for (size_t i = 1; i < pts.size(); ++i)
    if (x <= pts[i].x) {
      const double t = (x - pts[i - 1].x) / std::max(pts[i].x - pts[i - 1].x, 1e-12);
      return pts[i - 1].y + t * (pts[i].y - pts[i - 1].y);
    }
  return pts.back().y;
}
struct Polyline {
  std::vector<glm::dvec2> pts;  // (x, y), ascending x
  double at(double x) const { return polyline_at(pts, x); }
};

Polyline make_polyline(std::vector<glm::dvec3> pts) {
  std::sort(pts.begin(), pts.end(), [](const glm::dvec3& a, const glm::dvec3& b) { return a.x < b.x; });
  Polyline l;
  for (const auto& p : pts) l.pts.push_back({p.x, p.y});
  return l;
}

// Half-width of the band about the lip line between the inner and outer lip
// corners that belongs to both lips (fraction of MW0).
constexpr double kCommissureBand = 0.01;

// The upper lid reaches at most this share of the way from the lid line to the
// brow's middle FP (4.3/4.4).
constexpr double kLidBrowShare = 0.7;

struct EyeFrame {
  bool valid = false;
  double x_min = 0, x_max = 0;  // band in x
  double z_min = 0;             // vertices behind this are not lids (socket, back of head)
  double up = 0, down = 0;      // band heights above / below the eye line
  Polyline line;
};

EyeFrame make_eye(const Face& face, FpId outer, FpId inner, FpId upper, FpId lower, FpId lower_outer,
                  FpId upper_fold, FpId brow_mid, const Fapu& fapu) {
  EyeFrame e;
  if (!face.has_fp(outer) || !face.has_fp(inner)) return e;
  const glm::dvec3 po = face.fp_position(outer), pi = face.fp_position(inner);
  std::vector<glm::dvec3> pts = {po, pi};
  const bool have_lids = face.has_fp(upper) && face.has_fp(lower);
  glm::dvec3 pu(0.0), pl(0.0);
  if (have_lids) {
    pu = face.fp_position(upper);
    pl = face.fp_position(lower);
    pts.push_back(0.5 * (pu + pl));
  }
  e.line = make_polyline(pts);
  const double width = std::abs(po.x - pi.x);
  if (!(width > 0.0)) return e;
  e.x_min = std::min(po.x, pi.x) - 0.15 * width;
  e.x_max = std::max(po.x, pi.x) + 0.15 * width;
  e.z_min = std::min(po.z, pi.z) - 0.3 * fapu.es0;
  // Heights: the lid FP above/below the eye line, plus a share of the way to the
  // brow (upper) or of the lower eyelid fold (lower).
  const double mid_x = 0.5 * (po.x + pi.x);
  const double y_mid = e.line.at(mid_x);
  const double half_open = have_lids ? std::max(pu.y - y_mid, 1e-6) : 0.5 * fapu.irisd0;
  const double half_open_low = have_lids ? std::max(y_mid - pl.y, 1e-6) : 0.5 * fapu.irisd0;
  if (face.has_fp(brow_mid) && face.fp_position(brow_mid).y > y_mid + half_open)
    e.up = half_open + 0.4 * (face.fp_position(brow_mid).y - y_mid - half_open);
  else
    e.up = 2.0 * half_open;
  // The upper lid reaches at least to its fold FP (3.13/3.14, "center of upper
  // outer eyelid"), with a margin of a tenth of that height (the recognition
  // harness's lid polygon has that FP as its top vertex).
  // Placed FPs can put the fold on the brow: the lid stops at kLidBrowShare of
  // the way up to the brow's middle FP.
  if (face.has_fp(upper_fold)) {
    const glm::dvec3 f = face.fp_position(upper_fold);
    double h = f.y - e.line.at(f.x);
    if (face.has_fp(brow_mid)) h = std::min(h, kLidBrowShare * (face.fp_position(brow_mid).y - e.line.at(f.x)));
    e.up = std::max(e.up, 1.1 * h);
  }
  if (face.has_fp(lower_outer) && face.fp_position(lower_outer).y < y_mid - half_open_low)
    e.down = 1.1 * (y_mid - face.fp_position(lower_outer).y);
  else
    e.down = 2.0 * half_open_low;
  e.valid = true;
  return e;
}


int find_opening_loop(const Mesh& mesh, const MeshTopology& topo, const glm::vec3& centre, double radius) {
  std::uint32_t v = 0;
  const std::int32_t loop = nearest_boundary_loop(mesh, topo, centre, &v);
  if (loop < 0) return -1;
  if (glm::length(glm::dvec3(mesh.positions[v]) - glm::dvec3(centre)) > radius) return -1;
  // The face's outer border can pass near an opening only on tiny meshes; an
  // opening loop is short compared with the search radius.
  if (loop_length(mesh, topo.boundary_loops[loop]) > 12.0 * radius) return -1;
  return loop;
}


}  // namespace

const char* to_string(Region r) {
  switch (r) {
    case Region::kNone: return "none";
    case Region::kUpperLip: return "upper_lip";
    case Region::kLowerLip: return "lower_lip";
    case Region::kUpperLidL: return "upper_lid_l";
    case Region::kLowerLidL: return "lower_lid_l";
    case Region::kUpperLidR: return "upper_lid_r";
    case Region::kLowerLidR: return "lower_lid_r";
  }
  return "?";
}

double mouth_line_y(const FaceRegions& regions, double x) { return polyline_at(regions.mouth_line, x); }

// Based on: the mouth and eye lines described in influence_zone.h. Labels come
// from FP lines rather than from the opening loops alone because closed meshes
// (MediaPipe's triangulated mouth and eyes, cgal-head's closed mouth) have no
// loop; where a loop exists it is recorded for the jaw walk and the checks.
Status compute_face_regions(const Face& face, int skin, const MeshTopology& topo, const Fapu& fapu,
                            FaceRegions* out) {
  if (skin < 0 || skin >= static_cast<int>(face.meshes.size()))
    return Status::error(Errc::kInvalidArgument, "compute_face_regions: no skin mesh");
  const Mesh& mesh = face.meshes[skin];
  FaceRegions r;
  r.label.assign(mesh.positions.size(), Region::kNone);

  // Mouth.
  const FpId k24{2, 4}, k25{2, 5}, k22{2, 2}, k23{2, 3};
  if (face.has_fp(k24) && face.has_fp(k25) && face.has_fp(k22) && face.has_fp(k23)) {
    r.has_mouth = true;
    std::vector<glm::dvec3> pts = {face.fp_position(k24), face.fp_position(k25),
                                   0.5 * (glm::dvec3(face.fp_position(k22)) + glm::dvec3(face.fp_position(k23)))};
    const FpId up_l{2, 6}, lo_l{2, 8}, up_r{2, 7}, lo_r{2, 9};
    if (face.has_fp(up_l) && face.has_fp(lo_l))
      pts.push_back(0.5 * (glm::dvec3(face.fp_position(up_l)) + glm::dvec3(face.fp_position(lo_l))));
    if (face.has_fp(up_r) && face.has_fp(lo_r))
      pts.push_back(0.5 * (glm::dvec3(face.fp_position(up_r)) + glm::dvec3(face.fp_position(lo_r))));
    Polyline line = make_polyline(pts);
    // With a mouth opening in the mesh, the line runs midway between the loop's
    // two lips (split at the vertices nearest the inner corners; the lower lip is
    // the chain with the lower mean y): FP 2.3 may sit below the inner contour
    // (Song), which would put the whole lower contour above the FP line.
    const glm::vec3 mouth_centre = 0.5f * (face.fp_position(k22) + face.fp_position(k23));
    r.mouth_loop = find_opening_loop(mesh, topo, mouth_centre, 0.25 * fapu.mw0);
    std::vector<std::uint32_t> lower_chain, upper_chain;
    if (r.mouth_loop >= 0) {
      const BoundaryLoop& loop = topo.boundary_loops[r.mouth_loop];
      auto nearest = [&](const glm::vec3& q) {
        std::uint32_t best = loop.vertices[0];
        float bd = std::numeric_limits<float>::infinity();
        for (std::uint32_t v : loop.vertices) {
          const float d = glm::length(mesh.positions[v] - q);
          if (d < bd) {
            bd = d;
            best = v;
          }
        }
        return best;
      };
      const std::uint32_t cl = nearest(face.fp_position(k24)), cr = nearest(face.fp_position(k25));
      std::vector<std::uint32_t> a = loop_path(loop, cl, cr, +1), b = loop_path(loop, cl, cr, -1);
      auto mean_y = [&](const std::vector<std::uint32_t>& c) {
        double y = 0;
        for (std::uint32_t v : c) y += mesh.positions[v].y;
        return c.empty() ? 0.0 : y / static_cast<double>(c.size());
      };
      if (a.size() > 2 && b.size() > 2) {
        if (mean_y(a) > mean_y(b)) std::swap(a, b);
        lower_chain = a;
        upper_chain = b;
        std::vector<glm::dvec3> lo, up;
        for (std::uint32_t v : lower_chain) lo.push_back(mesh.positions[v]);
        for (std::uint32_t v : upper_chain) up.push_back(mesh.positions[v]);
        const Polyline pl = make_polyline(lo), pu = make_polyline(up);
        std::vector<glm::dvec3> mid;
        for (const auto& q : pl.pts) mid.push_back({q.x, 0.5 * (q.y + pu.at(q.x)), 0.0});
        for (const auto& q : pu.pts) mid.push_back({q.x, 0.5 * (q.y + pl.at(q.x)), 0.0});
        line = make_polyline(mid);
      }
    }
    r.mouth_line = line.pts;
    double x_min = std::min(face.fp_position(k24).x, face.fp_position(k25).x);
    double x_max = std::max(face.fp_position(k24).x, face.fp_position(k25).x);
    for (FpId c : {FpId{8, 3}, FpId{8, 4}})
      if (face.has_fp(c)) {
        x_min = std::min<double>(x_min, face.fp_position(c).x);
        x_max = std::max<double>(x_max, face.fp_position(c).x);
      }
    // Lips are told apart only between the inner corners (less a margin): at and
    // beyond the corners the lips join (the commissure), which both lips' muscles move.
    const double x_in_min = std::min(face.fp_position(k24).x, face.fp_position(k25).x) + 0.03 * fapu.mw0;
    const double x_in_max = std::max(face.fp_position(k24).x, face.fp_position(k25).x) - 0.03 * fapu.mw0;
    const double z_corner = std::min(face.fp_position(k24).z, face.fp_position(k25).z);
    const double z_min = z_corner - 0.6 * fapu.mw0;
    const double y_top = face.has_fp({9, 15}) ? face.fp_position({9, 15}).y
                                                 : face.fp_position(k22).y + fapu.mns0;
    const double y_bottom = face.has_fp({2, 1}) ? face.fp_position({2, 1}).y
                                                   : face.fp_position(k23).y - 1.5 * fapu.mns0;
    // Between the inner and the outer lip corners (the commissure) the line runs
    // on to the outer corners 8.3/8.4; there a band of kCommissureBand·MW0 about
    // the line is left to both lips (where they join, both lips' muscles move it).
    Polyline outer_line = line;
    for (FpId c : {FpId{8, 3}, FpId{8, 4}})
      if (face.has_fp(c)) {
        const glm::dvec3 q = face.fp_position(c);
        if (q.x > outer_line.pts.back().x) outer_line.pts.push_back({q.x, q.y});
        if (q.x < outer_line.pts.front().x) outer_line.pts.insert(outer_line.pts.begin(), glm::dvec2(q.x, q.y));
      }
    const double band = kCommissureBand * fapu.mw0;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::dvec3 p = mesh.positions[v];
      if (p.x <= x_min || p.x >= x_max || p.z < z_min || p.y > y_top || p.y < y_bottom) continue;
      if (p.x <= x_in_min || p.x >= x_in_max) {
        const double dy = p.y - outer_line.at(p.x);
        if (std::abs(dy) > band) r.label[v] = dy > 0 ? Region::kUpperLip : Region::kLowerLip;
        continue;
      }
      r.label[v] = p.y >= line.at(p.x) ? Region::kUpperLip : Region::kLowerLip;
    }
    // The loop's own chains, and the lip FPs, are always on their own side.
    auto force = [&](std::uint32_t v, Region label) {
      const glm::dvec3 p = mesh.positions[v];
      if (p.x > x_in_min && p.x < x_in_max) r.label[v] = label;
    };
    for (std::uint32_t c : lower_chain)
      for (size_t v = 0; v < mesh.positions.size(); ++v)
        if (topo.canon(static_cast<std::uint32_t>(v)) == c) force(static_cast<std::uint32_t>(v), Region::kLowerLip);
    for (std::uint32_t c : upper_chain)
      for (size_t v = 0; v < mesh.positions.size(); ++v)
        if (topo.canon(static_cast<std::uint32_t>(v)) == c) force(static_cast<std::uint32_t>(v), Region::kUpperLip);
    for (FpId id : {FpId{2, 2}, FpId{2, 6}, FpId{2, 7}, FpId{8, 1}, FpId{8, 5}, FpId{8, 6}})
      if (face.has_fp(id) && face.fps[fp_dense_index(id)]->mesh == skin) force(face.fps[fp_dense_index(id)]->vertex, Region::kUpperLip);
    for (FpId id : {FpId{2, 3}, FpId{2, 8}, FpId{2, 9}, FpId{8, 2}, FpId{8, 7}, FpId{8, 8}})
      if (face.has_fp(id) && face.fps[fp_dense_index(id)]->mesh == skin) force(face.fps[fp_dense_index(id)]->vertex, Region::kLowerLip);
  }

  // Eyes (left = +X: outer 3.7, inner 3.11, lids 3.1/3.3, lower fold 3.9, brow 4.3).
  struct EyeSpec {
    FpId outer, inner, upper, lower, lower_outer, upper_fold, brow;
    Region up_label, low_label;
    bool* has;
    int* loop;
  };
  const EyeSpec eyes[2] = {
      {{3, 7}, {3, 11}, {3, 1}, {3, 3}, {3, 9}, {3, 13}, {4, 3}, Region::kUpperLidL, Region::kLowerLidL, &r.has_eye_l,
       &r.eye_loop_l},
      {{3, 12}, {3, 8}, {3, 2}, {3, 4}, {3, 10}, {3, 14}, {4, 4}, Region::kUpperLidR, Region::kLowerLidR, &r.has_eye_r,
       &r.eye_loop_r},
  };
  for (const EyeSpec& s : eyes) {
    const EyeFrame e = make_eye(face, s.outer, s.inner, s.upper, s.lower, s.lower_outer, s.upper_fold, s.brow, fapu);
    if (!e.valid) continue;
    *s.has = true;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::dvec3 p = mesh.positions[v];
      if (p.x < e.x_min || p.x > e.x_max || p.z < e.z_min) continue;
      const double y0 = e.line.at(p.x);
      if (p.y >= y0 && p.y <= y0 + e.up)
        r.label[v] = s.up_label;
      else if (p.y < y0 && p.y >= y0 - e.down)
        r.label[v] = s.low_label;
    }
    const glm::vec3 centre = 0.5f * (face.fp_position(s.outer) + face.fp_position(s.inner));
    *s.loop = find_opening_loop(mesh, topo, centre, 0.5 * std::abs(face.fp_position(s.outer).x -
                                                                   face.fp_position(s.inner).x));
  }
  *out = std::move(r);
  return Status::success();
}

}  // namespace fba
