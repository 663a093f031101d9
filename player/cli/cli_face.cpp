// fbaplayer face: describe a face (meshes, roles, FPs, FAPU), place missing
// FPs, draw them, convert the face to .glb.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <glm/vec4.hpp>

#include "fba/face/face_check.h"
#include "fba/face/fp_placement.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_common.h"
#include "player/io/face_io.h"
#include "player/io/gltf_face.h"
#include "player/render/png.h"
#include "player/render/renderer.h"
#include "player/render/text_overlay.h"

namespace fba::player {
namespace {

const char* kUsage =
    "usage: fbaplayer face FACE [options]\n"
    "  Prints the face's meshes, roles, feature points and FAPU.\n"
    "  FACE: .glb .gltf .obj .off .wrl\n"
    "options:\n"
    "  --fdp FILE          sidecar FDP: fba JSON (.json) or Xface XML (.fdp)\n"
    "  --up AXIS           source axis that is up (+x -x +y -y +z -z; default +y)\n"
    "  --front AXIS        source axis the face looks along (default +z)\n"
    "  --scale S           model units per source unit (default 1)\n"
    "  --flip-textures     flip texture images vertically (TGAs stored top-down)\n"
    "  --place             place missing feature points by geometry (fba/face/fp_placement.h)\n"
    "  --no-check          skip the plausibility check (inspect a broken face)\n"
    "  --write OUT.glb     write the face (with its FPs and roles in extras) as glTF\n"
    "  --fp-image OUT.png  draw the face with its feature points labelled\n"
    "  --size N            image size in pixels (default 1024)\n"
    "  --yaw DEG           camera yaw for --fp-image (default 0: front view)\n"
    "  --reference FILE    JSON {\"points\": {\"2.1\": vertex, ...}}: print each FP's distance\n"
    "                      from the reference vertex of the skin mesh, in ES0 units\n";

// FP colour: declared (green), placed on a vertex (yellow), explicit point (cyan).
void draw_fps(const Face& face, const Camera& cam, const std::map<int, bool>& placed, Image* img) {
  const int w = img->width, h = img->height;
  auto put = [&](int x, int y, const std::uint8_t* rgb) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    std::uint8_t* p = &img->rgba[(static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)) * 4];
    p[0] = rgb[0];
    p[1] = rgb[1];
    p[2] = rgb[2];
    p[3] = 255;
  };
  const int r = std::max(2, w / 300);
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    const auto& fp = face.fps[static_cast<size_t>(d)];
    if (!fp) continue;
    const glm::vec4 clip = cam.view_projection * glm::vec4(fp->position, 1.0f);
    if (clip.w <= 0) continue;
    const int px = static_cast<int>(std::lround((clip.x / clip.w * 0.5 + 0.5) * w));
    const int py = static_cast<int>(std::lround((1.0 - (clip.y / clip.w * 0.5 + 0.5)) * h));
    static const std::uint8_t kDeclared[3] = {60, 230, 60}, kPlaced[3] = {255, 220, 0}, kPoint[3] = {0, 220, 255},
                              kBlack[3] = {0, 0, 0};
    const std::uint8_t* col = fp->mesh < 0 ? kPoint : (placed.count(d) ? kPlaced : kDeclared);
    for (int dy = -r - 1; dy <= r + 1; ++dy)
      for (int dx = -r - 1; dx <= r + 1; ++dx) {
        const int q = dx * dx + dy * dy;
        if (q <= r * r) put(px + dx, py + dy, col);
        else if (q <= (r + 1) * (r + 1)) put(px + dx, py + dy, kBlack);
      }
    TextStyle style;
    style.scale = std::max(1, w / 700);
    style.color[0] = col[0];
    style.color[1] = col[1];
    style.color[2] = col[2];
    draw_text(img, px + r + 2, py - text_height(style.scale) / 2, to_string(fp_from_dense_index(d)), style);
  }
}

Status compare_reference(const Face& face, const std::string& path, const Fapu& fapu, const std::map<int, bool>& placed) {
  std::ifstream in(path);
  if (!in) return Status::error(Errc::kIoError, path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // Minimal reader for {"points": {"2.1": 152, ...}}: pairs of "id": number inside "points".
  const size_t start = text.find("\"points\"");
  if (start == std::string::npos) return Status::error(Errc::kSyntax, path + ": no \"points\" object");
  const size_t open = text.find('{', start), close = text.find('}', start);
  if (open == std::string::npos || close == std::string::npos) return Status::error(Errc::kSyntax, path + ": bad \"points\" object");
  const int skin = face.find_mesh(MeshRole::kSkin);
  const Mesh& m = face.meshes[static_cast<size_t>(skin)];
  std::istringstream body(text.substr(open + 1, close - open - 1));
  std::string item;
  double sum = 0, worst = 0;
  int n = 0;
  std::printf("distance from %s (ES0 = %.4g):\n", path.c_str(), fapu.es0);
  while (std::getline(body, item, ',')) {
    const size_t q1 = item.find('"'), q2 = item.find('"', q1 + 1), colon = item.find(':', q2);
    if (q1 == std::string::npos || q2 == std::string::npos || colon == std::string::npos) continue;
    const auto id = parse_fp_id(item.substr(q1 + 1, q2 - q1 - 1));
    const long v = std::strtol(item.c_str() + colon + 1, nullptr, 10);
    if (!id || v < 0 || v >= static_cast<long>(m.positions.size())) continue;
    if (!face.has_fp(*id)) {
      std::printf("  %-5s missing\n", to_string(*id).c_str());
      continue;
    }
    const double dist = glm::length(face.fp_position(*id) - m.positions[static_cast<size_t>(v)]) / fapu.es0;
    const bool was_placed = placed.count(fp_dense_index(*id)) > 0;
    std::printf("  %-5s %.3f ES0%s\n", to_string(*id).c_str(), dist, was_placed ? "" : " (declared)");
    if (was_placed) {
      sum += dist;
      worst = std::max(worst, dist);
      ++n;
    }
  }
  if (n > 0) std::printf("  placed points: %d, mean %.3f ES0, max %.3f ES0\n", n, sum / n, worst);
  return Status::success();
}

}  // namespace

int cli_face(const Args& args) {
  ParsedArgs a;
  const std::vector<OptionSpec> specs = {{"fdp", true},     {"up", true},        {"front", true},     {"scale", true},
                                         {"flip-textures", false}, {"place", false}, {"no-check", false}, {"write", true},
                                         {"fp-image", true}, {"size", true},      {"yaw", true},       {"reference", true}};
  if (int code = 0; !parse_command(args, specs, kUsage, 1, 1, {}, &a, &code)) return code;
  FaceLoadOptions lo;
  lo.fdp_path = a.get_or("fdp", "");
  lo.up = a.get_or("up", "");
  lo.front = a.get_or("front", "");
  lo.flip_textures = a.has("flip-textures");
  if (a.has("scale"))
    if (Status st = parse_double_option(a, "scale", &lo.scale); !st) return report_usage_error(st);
  const bool place = a.has("place");
  const bool check = !a.has("no-check");
  lo.check = check && !place;  // with --place the check runs after placement
  lo.require_fapu = !place;
  long long size = 1024;
  if (a.has("size"))
    if (Status st = parse_int_option(a, "size", 16, 8192, &size); !st) return report_usage_error(st);
  double yaw = 0;
  if (a.has("yaw"))
    if (Status st = parse_double_option(a, "yaw", &yaw); !st) return report_usage_error(st);

  Face face;
  std::vector<std::string> warnings;
  Status st = load_face(a.positional[0], lo, &face, &warnings);
  for (const std::string& w : warnings) report_warning(w);
  if (!st) return report_error(st);

  std::map<int, bool> placed;
  PlacementReport prep;
  if (place) {
    if (st = place_missing_fps(&face, &prep); !st) return report_error(Status::error(st.code, a.positional[0] + ": " + st.message));
    for (const PlacedFp& p : prep.placed) placed[fp_dense_index(p.id)] = true;
    for (const std::string& n : prep.notes) report_warning(a.positional[0] + ": " + n);
  }
  FaceReport report;
  if (check || place) {
    FaceCheckOptions co;
    co.require_fapu = check;
    st = check_face(face, co, &report);
    if (!st && check) return report_error(Status::error(st.code, a.positional[0] + ": " + st.message));
    if (place)
      for (const std::string& w : report.warnings) report_warning(a.positional[0] + ": " + w);
  }

  std::printf("face %s\n", face.name.c_str());
  std::printf("meshes: %zu, textures: %zu\n", face.meshes.size(), face.textures.size());
  for (size_t i = 0; i < face.meshes.size(); ++i) {
    const Mesh& m = face.meshes[i];
    std::printf("  %zu %-22s %-11s %6zu vertices %6zu triangles%s%s\n", i, m.name.c_str(), to_string(m.role),
                m.positions.size(), m.triangles.size(), m.texture >= 0 ? "  textured" : "",
                m.role == MeshRole::kOther ? (m.follows == Attachment::kSkin ? "  follows skin" : "  follows head") : "");
  }
  int count = 0;
  for (const auto& fp : face.fps) count += fp ? 1 : 0;
  std::printf("feature points: %d of %d\n", count, kNumFeaturePoints);
  std::map<int, std::string> rule;
  for (const PlacedFp& p : prep.placed) rule[fp_dense_index(p.id)] = p.rule;
  for (int d = 0; d < kNumFeaturePoints; ++d) {
    const auto& fp = face.fps[static_cast<size_t>(d)];
    if (!fp) continue;
    char where[64];
    if (fp->mesh >= 0) std::snprintf(where, sizeof where, "mesh %d vertex %d", fp->mesh, fp->vertex);
    else std::snprintf(where, sizeof where, "point");
    std::printf("  %-5s %-20s (%9.4f %9.4f %9.4f)%s%s\n", to_string(fp_from_dense_index(d)).c_str(), where, fp->position.x,
                fp->position.y, fp->position.z, rule.count(d) ? "  placed: " : "", rule.count(d) ? rule[d].c_str() : "");
  }
  std::string missing;
  for (FpId id : required_sample_fps())
    if (!face.has_fp(id)) missing += " " + to_string(id);
  if (!missing.empty()) std::printf("missing for muscles/jaw:%s\n", missing.c_str());
  if (report.has_fapu) {
    const Fapu& f = report.fapu;
    std::printf("FAPU0 (model units): ES0 %.4g  IRISD0 %.4g  ENS0 %.4g  MNS0 %.4g  MW0 %.4g\n", f.es0, f.irisd0, f.ens0, f.mns0, f.mw0);
    std::printf("ratios: ES0/MW0 %.3f  ENS0/MNS0 %.3f\n", f.es0 / f.mw0, f.ens0 / f.mns0);
  } else {
    std::printf("FAPU: not computable (missing feature points)\n");
  }

  if (auto ref = a.get("reference")) {
    if (!report.has_fapu) return report_error(Status::error(Errc::kMissingFeaturePoint, "--reference needs the FAPU (ES0)"));
    if (st = compare_reference(face, *ref, report.fapu, placed); !st) return report_error(st);
  }
  if (auto out = a.get("fp-image")) {
    RenderOptions ro;
    ro.width = ro.height = static_cast<int>(size);
    ro.camera.yaw_deg = yaw;
    Renderer renderer;
    if (st = renderer.init(face, ro); !st) return report_error(st);
    Image img;
    if (st = renderer.render(fba::MeshPositions(face.meshes.size()), &img); !st) return report_error(st);
    draw_fps(face, renderer.camera(), placed, &img);
    if (st = write_png(*out, img); !st) return report_error(st);
    std::printf("wrote %s\n", out->c_str());
  }
  if (auto out = a.get("write")) {
    GltfWriteOptions wo;
    std::string ext = *out;
    wo.binary = !(ext.size() >= 5 && ext.compare(ext.size() - 5, 5, ".gltf") == 0);
    if (st = write_gltf_face(face, *out, wo); !st) return report_error(st);
    std::printf("wrote %s\n", out->c_str());
  }
  return 0;
}

}  // namespace fba::player
