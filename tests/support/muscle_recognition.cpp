#include "tests/support/muscle_recognition.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <tuple>

#include <glm/geometric.hpp>

#include "fba/mapping/build_rig.h"
#include "fba/mapping/animate.h"
#include "fba/eval/fap_fidelity.h"
#include "fba/muscles/linear_muscle.h"
#include "fba/muscles/sphincter_muscle.h"

namespace fba::eval {
namespace {

// Based on: the even-odd ray crossing rule for a point in a simple polygon.
bool in_polygon(const std::vector<glm::dvec2>& poly, glm::dvec2 p) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const glm::dvec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

double distance_to_polyline(const std::vector<glm::dvec2>& line, glm::dvec2 p) {
  double best = 1e300;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const glm::dvec2 a = line[i], ab = line[i + 1] - line[i];
    const double l2 = glm::dot(ab, ab);
    const double t = l2 > 0 ? std::clamp(glm::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, glm::length(p - (a + t * ab)));
  }
  return best;
}

// One region (a lip or a lid) recognised from FPs, independently of the rig.
// Vertices within `band` of the line that separates it from its partner (the
// lip line, the lid line) lie on both (a closed mouth or eye, the lip
// corners) and are not claimed.
struct FpRegion {
  bool valid = false;
  std::vector<glm::dvec2> polygon;    // front projection (x, y)
  std::vector<glm::dvec2> separator;  // the lip / lid line, front projection
  double band = 0;
  double z_min = 0;                   // vertices behind this are not on the region
  bool contains(const glm::vec3& p) const {
    const glm::dvec2 q(p.x, p.y);
    return valid && p.z >= z_min && in_polygon(polygon, q) && distance_to_polyline(separator, q) >= band;
  }
};

std::vector<glm::dvec2> fp_line(const Face& face, std::initializer_list<std::initializer_list<FpId>> points) {
  std::vector<glm::dvec2> line;
  for (const auto& avg : points) {
    glm::dvec2 sum(0.0);
    for (FpId id : avg) {
      if (!face.has_fp(id)) return {};
      sum += glm::dvec2(face.fp_position(id).x, face.fp_position(id).y);
    }
    line.push_back(sum / static_cast<double>(avg.size()));
  }
  return line;
}

FpRegion make_region(const Face& face, std::initializer_list<FpId> ring) {
  FpRegion r;
  double lo_z = 1e300, lo_x = 1e300, hi_x = -1e300;
  for (FpId id : ring) {
    if (!face.has_fp(id)) return FpRegion{};
    const glm::vec3 p = face.fp_position(id);
    r.polygon.emplace_back(p.x, p.y);
    lo_z = std::min(lo_z, static_cast<double>(p.z));
    lo_x = std::min(lo_x, static_cast<double>(p.x));
    hi_x = std::max(hi_x, static_cast<double>(p.x));
  }
  r.z_min = lo_z - 0.5 * (hi_x - lo_x);
  r.valid = true;
  return r;
}

// Width of the shared band along the lip and lid lines, fraction of MW0 / the eye-corner span.
constexpr double kBand = 0.02;
// Highest share of the lid-line-to-brow height the upper lid may reach.
constexpr double kLidBrowShare = 0.7;

enum RegionId { kUpperLip, kLowerLip, kUpperLidL, kLowerLidL, kUpperLidR, kLowerLidR, kNumRegions };
const char* kRegionNames[kNumRegions] = {"upper lip", "lower lip", "upper lid L", "lower lid L", "upper lid R", "lower lid R"};

std::array<FpRegion, kNumRegions> face_regions(const Face& f) {
  std::array<FpRegion, kNumRegions> r;
  r[kUpperLip] = make_region(f, {{8, 4}, {8, 6}, {8, 1}, {8, 5}, {8, 3}, {2, 4}, {2, 6}, {2, 2}, {2, 7}, {2, 5}});
  r[kLowerLip] = make_region(f, {{8, 3}, {8, 7}, {8, 2}, {8, 8}, {8, 4}, {2, 5}, {2, 9}, {2, 3}, {2, 8}, {2, 4}});
  r[kUpperLidL] = make_region(f, {{3, 7}, {3, 13}, {3, 11}, {3, 1}});
  r[kUpperLidR] = make_region(f, {{3, 12}, {3, 14}, {3, 8}, {3, 2}});
  // The upper lid ends below the eyebrow: its fold FP (3.13/3.14, polygon vertex
  // 1) is lowered to at most kLidBrowShare of the way from the lid line
  // (½(3.1 + 3.3)) up to the brow's middle FP (4.3/4.4). Placed FPs can put the
  // fold on the brow (cgal-head: 3.13 and 4.3 are one vertex), which would make
  // every brow muscle "move the upper lid" at its own insertion point.
  for (auto [g, lid_up, lid_low, brow] : {std::tuple<int, FpId, FpId, FpId>{kUpperLidL, {3, 1}, {3, 3}, {4, 3}},
                                           {kUpperLidR, {3, 2}, {3, 4}, {4, 4}}}) {
    if (!r[g].valid || !f.has_fp(brow)) continue;
    const double y_line = 0.5 * (f.fp_position(lid_up).y + f.fp_position(lid_low).y);
    const double y_cap = y_line + kLidBrowShare * (f.fp_position(brow).y - y_line);
    r[g].polygon[1].y = std::min(r[g].polygon[1].y, y_cap);
  }
  r[kLowerLidL] = make_region(f, {{3, 7}, {3, 3}, {3, 11}, {3, 9}});
  r[kLowerLidR] = make_region(f, {{3, 12}, {3, 4}, {3, 8}, {3, 10}});
  const auto lip_line = fp_line(f, {{{8, 4}}, {{2, 5}}, {{2, 7}, {2, 9}}, {{2, 2}, {2, 3}}, {{2, 6}, {2, 8}}, {{2, 4}}, {{8, 3}}});
  const auto lid_l = fp_line(f, {{{3, 7}}, {{3, 1}, {3, 3}}, {{3, 11}}});
  const auto lid_r = fp_line(f, {{{3, 12}}, {{3, 2}, {3, 4}}, {{3, 8}}});
  const double mw0 = f.has_fp({8, 3}) && f.has_fp({8, 4}) ? std::abs(f.fp_position({8, 3}).x - f.fp_position({8, 4}).x) : 0.0;
  const double es0 = f.has_fp({3, 7}) && f.has_fp({3, 12}) ? std::abs(f.fp_position({3, 7}).x - f.fp_position({3, 12}).x) : 0.0;
  for (int g : {kUpperLip, kLowerLip}) {
    r[g].separator = lip_line;
    r[g].band = kBand * mw0;
    r[g].valid = r[g].valid && !lip_line.empty();
  }
  for (int g : {kUpperLidL, kLowerLidL, kUpperLidR, kLowerLidR}) {
    r[g].separator = g <= kLowerLidL ? lid_l : lid_r;
    r[g].band = kBand * es0;
    r[g].valid = r[g].valid && !r[g].separator.empty();
  }
  return r;
}

// Regions a field may not move (see the header).
std::array<bool, kNumRegions> forbidden(const MuscleDef& def, const std::string& field_name) {
  std::array<bool, kNumRegions> no{};
  const bool upper_half = field_name.find("_upper") != std::string::npos;
  const bool lower_half = field_name.find("_lower") != std::string::npos;
  for (int r = kUpperLidL; r <= kLowerLidR; ++r) no[r] = true;  // lids: only the oculi, below
  switch (def.cut) {
    case ZoneCut::kNone: break;
    case ZoneCut::kAboveMouth: no[kLowerLip] = true; break;
    case ZoneCut::kBelowMouth: no[kUpperLip] = true; break;
    case ZoneCut::kAboveEyes:
    case ZoneCut::kBelowEyes: no[kUpperLip] = no[kLowerLip] = true; break;
    case ZoneCut::kEyelids: {
      no[kUpperLip] = no[kLowerLip] = true;
      const bool left = def.side == Side::kLeft;
      const int up = left ? kUpperLidL : kUpperLidR, down = left ? kLowerLidL : kLowerLidR;
      no[up] = lower_half;
      no[down] = upper_half;
      break;
    }
  }
  return no;
}

int nearest(const std::vector<glm::vec3>& pts, const glm::dvec3& p) {
  int best = -1;
  double bd = 1e300;
  for (size_t i = 0; i < pts.size(); ++i) {
    const double d = glm::length(glm::dvec3(pts[i]) - p);
    if (d < bd) {
      bd = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// Full contraction: full_contraction() (fba/muscles/muscle_table.h), the one the rig is shaped for.

void append(std::string* s, const std::string& what) {
  if (!s->empty()) *s += "; ";
  *s += what;
}

void check_field(const Face& face, const Rig& rig, const MuscleDef& def, int field_index,
                 const std::array<FpRegion, kNumRegions>& regions, RigFrame* frame, MuscleResult* r) {
  const DisplacementField& field = rig.fields[field_index];
  const int skin = rig.skin_mesh;
  double max_delta = 0;
  for (const FieldPart& part : field.parts)
    for (const glm::vec3& d : part.deltas) max_delta = std::max(max_delta, static_cast<double>(glm::length(d)));
  if (max_delta <= 0) {
    r->direction = r->zone = r->openings = r->no_flip = false;
    append(&r->detail, field.name + ": empty field");
    return;
  }
  const double es0 = rig.fapu.es0;
  const double eps = 1e-6 * es0;

  // Geometric zone of the paper.
  // The key points as the rig places them (placed_key_points: a vertical_pull row's attachment).
  std::array<glm::dvec3, 3> keys;
  const glm::dvec3 *k0 = &keys[0], *k1 = &keys[1], *k2 = &keys[2];
  if (!placed_key_points(def, face.fp_lookup(), &keys)) {
    r->direction = r->zone = false;
    append(&r->detail, field.name + ": key points missing");
    return;
  }
  LinearMuscle lm;
  SphincterMuscle sm;
  double full = 0;  // the largest displacement at full contraction, model units
  if (def.kind == MuscleKind::kLinear) {
    lm = make_linear_muscle(*k0, *k1, *k2);
    full = full_contraction(lm);
  } else {
    sm = make_sphincter_muscle(*k0, *k1, *k2, def.reach, def.corner_power, def.across,
                               glm::dvec3(0.0, 0.0, def.protrusion));
    full = full_contraction(sm);
  }
  reset_pose(&frame->pose);
  frame->pose.weights[field_index] = static_cast<float>(full / max_delta);
  evaluate(rig, frame->pose, &frame->positions);

  int outside = 0, other_mesh = 0, wrong_side = 0, towards_bad = 0, moved = 0;
  std::array<int, kNumRegions> wrong_count{};
  const std::array<bool, kNumRegions> no = forbidden(def, field.name);
  // A corner muscle (insertion at a lip corner) carries the other lip along at
  // the commissure (carry_field_across_commissure): the other lip may move near
  // the corner, within kCommissureReach muscle lengths of the insertion, never
  // farther (its middle stays).
  constexpr double kCommissureReach = 0.75;
  const bool corner = def.kind == MuscleKind::kLinear && is_lip_corner_insertion(def.key[1]);
  auto carried = [&](int g, const glm::dvec3& p0) {
    if (!corner || !((def.cut == ZoneCut::kAboveMouth && g == kLowerLip) || (def.cut == ZoneCut::kBelowMouth && g == kUpperLip)))
      return false;
    return glm::length(p0 - *k1) <= kCommissureReach * glm::length(*k1 - *k0);
  };
  for (size_t m = 0; m < rig.neutral.size(); ++m) {
    // Meshes that follow the skin move with it: brows and lashes, and the rim
    // of a mouth bag next to the lips (Rig::skin_bindings).
    const bool follower = m < rig.skin_bindings.size() && !rig.skin_bindings[m].empty();
    for (size_t v = 0; v < rig.neutral[m].size(); ++v) {
      const glm::dvec3 p0(rig.neutral[m][v]), p1(frame->positions[m][v]);
      const glm::dvec3 d = p1 - p0;
      if (!(glm::length(d) > eps)) continue;
      if (static_cast<int>(m) != skin) {
        if (!follower) ++other_mesh;
        continue;
      }
      ++moved;
      const bool in = def.kind == MuscleKind::kLinear ? in_zone(lm, p0) : elliptic_radius(sm, p0) < 1.0 + 1e-9;
      if (!in) ++outside;
      if (def.kind == MuscleKind::kSphincter && glm::dot(d, sm.epicenter - p0) <= 0) ++towards_bad;
      for (int g = 0; g < kNumRegions; ++g)
        if (no[g] && regions[g].contains(rig.neutral[m][v]) && !carried(g, p0)) {
          ++wrong_side;
          ++wrong_count[g];
          if (std::getenv("FBA_RECOGNITION_DEBUG"))
            std::fprintf(stderr, "%s: vertex %zu (%.3f %.3f %.3f) in %s moves %.3g\n", field.name.c_str(), v, p0.x, p0.y,
                         p0.z, kRegionNames[g], glm::length(d));
        }
    }
  }
  char buf[256];
  if (outside || other_mesh) {
    r->zone = false;
    std::snprintf(buf, sizeof buf, "%s: %d vertices outside the zone, %d on other meshes", field.name.c_str(), outside,
                  other_mesh);
    append(&r->detail, buf);
  }
  if (wrong_side) {
    r->openings = false;
    std::string which;
    for (int g = 0; g < kNumRegions; ++g)
      if (wrong_count[g]) which += std::string(which.empty() ? "" : ", ") + kRegionNames[g] + " " + std::to_string(wrong_count[g]);
    append(&r->detail, field.name + ": moves the wrong side (" + which + ")");
  }
  if (def.kind == MuscleKind::kLinear) {
    const int ip = nearest(rig.neutral[skin], *k1);
    const glm::dvec3 p0(rig.neutral[skin][ip]);
    const glm::dvec3 d = glm::dvec3(frame->positions[skin][ip]) - p0;
    const glm::dvec3 to_ap = *k0 - p0;
    const double c = glm::length(d) > eps && glm::length(to_ap) > 0
                         ? glm::dot(d, to_ap) / (glm::length(d) * glm::length(to_ap))
                         : 0.0;
    if (c < 0.9) {
      r->direction = false;
      std::snprintf(buf, sizeof buf, "%s: insertion point moves %.3g ES0 with cosine %.2f towards AP", field.name.c_str(),
                    glm::length(d) / es0, c);
      append(&r->detail, buf);
    }
  } else if (towards_bad || moved == 0) {
    r->direction = false;
    std::snprintf(buf, sizeof buf, "%s: %d of %d vertices not moving towards the epicentre", field.name.c_str(),
                  towards_bad, moved);
    append(&r->detail, buf);
  }
  const int flipped = count_flipped_triangles(rig.neutral[skin], frame->positions[skin], face.meshes[skin].triangles);
  if (flipped) {
    r->no_flip = false;
    append(&r->detail, field.name + ": " + std::to_string(flipped) + " flipped triangles");
  }
}

JawResult check_jaw(const Face& face, const Rig& rig, RigFrame* frame) {
  JawResult j;
  if (rig.drives[2].action == FapAction::kNone) {
    j.detail = "no jaw: " + rig.drives[2].note;
    return j;
  }
  FapValues values;
  values.set(3, fap_test_value(3));  // a quarter of open_jaw's default range, as in fap_fidelity
  animate(rig, values, frame);
  auto moved = [&](FpId id) -> std::optional<double> {
    if (!face.has_fp(id)) return std::nullopt;
    const FeaturePoint& fp = *face.fps[fp_dense_index(id)];
    if (fp.mesh < 0) return std::nullopt;
    return glm::length(frame->positions[fp.mesh][fp.vertex] - rig.neutral[fp.mesh][fp.vertex]);
  };
  const auto drop = moved({2, 1});
  if (!drop || *drop <= 0) {
    j.detail = "2.1 does not move";
    return j;
  }
  j.ok = true;
  char buf[160];
  // A closed mouth whose upper and lower lip FPs share vertices cannot open.
  for (auto [up, low] : {std::pair<FpId, FpId>{{2, 2}, {2, 3}}, {{2, 6}, {2, 8}}, {{2, 7}, {2, 9}}})
    if (face.has_fp(up) && face.has_fp(low) && face.fps[fp_dense_index(up)]->mesh >= 0 &&
        face.fps[fp_dense_index(up)]->mesh == face.fps[fp_dense_index(low)]->mesh &&
        face.fps[fp_dense_index(up)]->vertex == face.fps[fp_dense_index(low)]->vertex) {
      j.ok = false;
      append(&j.detail, to_string(up) + " and " + to_string(low) + " are the same vertex (closed mouth, lips not split)");
    }
  for (FpId id : {FpId{2, 1}, FpId{2, 3}, FpId{2, 10}, FpId{8, 2}}) {
    const auto m = moved(id);
    if (!m) continue;
    if (*m < 0.25 * *drop) {
      j.ok = false;
      std::snprintf(buf, sizeof buf, "%s moves only %.0f%% of 2.1's drop", to_string(id).c_str(), 100 * *m / *drop);
      append(&j.detail, buf);
    }
  }
  for (FpId id : {FpId{2, 2}, FpId{8, 1}, FpId{9, 3}}) {
    const auto m = moved(id);
    if (m && *m > 0.02 * *drop) {
      j.ok = false;
      std::snprintf(buf, sizeof buf, "%s moves %.0f%% of 2.1's drop", to_string(id).c_str(), 100 * *m / *drop);
      append(&j.detail, buf);
    }
  }
  for (size_t m = 0; m < face.meshes.size(); ++m) {
    const MeshRole role = face.meshes[m].role;
    if (role != MeshRole::kTeethLower && role != MeshRole::kEyeLeft && role != MeshRole::kEyeRight) continue;
    double sum = 0, mx = 0;
    for (size_t v = 0; v < rig.neutral[m].size(); ++v) {
      const double d = glm::length(frame->positions[m][v] - rig.neutral[m][v]);
      sum += d;
      mx = std::max(mx, d);
    }
    const double mean = rig.neutral[m].empty() ? 0 : sum / rig.neutral[m].size();
    if (role == MeshRole::kTeethLower && mean < 0.25 * *drop) {
      j.ok = false;
      std::snprintf(buf, sizeof buf, "lower teeth move only %.0f%% of 2.1's drop", 100 * mean / *drop);
      append(&j.detail, buf);
    }
    if (role != MeshRole::kTeethLower && mx > 0.02 * *drop) {
      j.ok = false;
      append(&j.detail, face.meshes[m].name + " (eye) moves");
    }
  }
  return j;
}

}  // namespace

Status recognise(const Face& face, const RigOptions& options, FaceRecognition* out) {
  Rig rig;
  if (Status s = build_rig(face, options, &rig); !s) return s;
  RigFrame frame = make_frame(rig);
  const auto regions = face_regions(face);
  const auto& table = muscle_table(options.variant);
  out->muscles.assign(kNumMuscles, MuscleResult{});
  for (int i = 0; i < kNumMuscles; ++i) {
    MuscleResult& r = out->muscles[i];
    r.muscle = i;
    r.direction = r.zone = r.openings = r.no_flip = true;
    for (size_t f = 0; f < rig.fields.size(); ++f) {
      if (rig.fields[f].kind != FieldKind::kMuscle || rig.fields[f].muscle != i) continue;
      r.built = true;
      check_field(face, rig, table[i], static_cast<int>(f), regions, &frame, &r);
    }
    if (!r.built) {
      std::string why;
      for (const std::string& n : rig.notes)
        if (n.find(table[i].name) != std::string::npos) why = n;
      r.detail = "not built" + (why.empty() ? std::string() : ": " + why);
    }
  }
  out->jaw = check_jaw(face, rig, &frame);
  return Status::success();
}

void RecognitionTable::add(const std::string& variant_name, VertexClass c, const FaceRecognition& r) {
  const int k = static_cast<int>(c);
  for (const MuscleResult& m : r.muscles) {
    ++total[m.muscle][k];
    if (m.ok())
      ++passed[m.muscle][k];
    else
      failures.push_back(variant_name + ": " + muscle_table(MuscleVariant::kCorrected)[m.muscle].name + ": " + m.detail);
  }
  ++jaw_total[k];
  if (r.jaw.ok)
    ++jaw_passed[k];
  else
    failures.push_back(variant_name + ": jaw: " + r.jaw.detail);
}

std::string RecognitionTable::format(const char* title) const {
  std::string s = std::string(title) + "\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-28s %-18s %-18s %-18s\n", "muscle", to_string(VertexClass::kUnder1000),
                to_string(VertexClass::k1000To4000), to_string(VertexClass::kOver4000));
  s += buf;
  auto cell = [](int p, int t) {
    char c[32];
    if (t == 0)
      std::snprintf(c, sizeof c, "-");
    else
      std::snprintf(c, sizeof c, "%d/%d (%.0f%%)", p, t, 100.0 * p / t);
    return std::string(c);
  };
  for (int i = 0; i < kNumMuscles; ++i) {
    std::snprintf(buf, sizeof buf, "%-28s %-18s %-18s %-18s\n", muscle_table(MuscleVariant::kCorrected)[i].name,
                  cell(passed[i][0], total[i][0]).c_str(), cell(passed[i][1], total[i][1]).c_str(),
                  cell(passed[i][2], total[i][2]).c_str());
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "%-28s %-18s %-18s %-18s\n", "jaw", cell(jaw_passed[0], jaw_total[0]).c_str(),
                cell(jaw_passed[1], jaw_total[1]).c_str(), cell(jaw_passed[2], jaw_total[2]).c_str());
  s += buf;
  return s;
}

}  // namespace fba::eval
