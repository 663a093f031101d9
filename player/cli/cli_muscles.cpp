// fbaplayer muscles FACE --image out.png: draws the face's muscles like the
// paper's Fig. 3 / Fig. 4 (zones coloured, AP -> IP arrows for linear muscles,
// the ellipse of each sphincter) and prints the table of muscles.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_common.h"
#include "player/io/face_io.h"
#include "player/render/png.h"
#include "player/render/renderer.h"

namespace fba::player {
namespace {

constexpr const char* kUsage =
    "usage: fbaplayer muscles [FACE] --image OUT.png [--variant corrected|paper] [--muscle NAME]\n"
    "                         [--size N] [--yaw D] [--pitch D] [--paper-zones] [--quiet]\n"
    "  Builds the face's rig and draws its muscles on the neutral face: each muscle's zone\n"
    "  in its own colour, AP -> IP arrows (linear muscles), the sphincters' ellipses.\n"
    "  Prints one line per muscle field: zone size, the paper's zone size, key points.\n"
    "  FACE        a face file (default: the bundled Song face)\n"
    "  --variant   key points: corrected (default) or paper (Tables 1-2 as printed)\n"
    "  --muscle    draw only the muscle fields whose name contains NAME (e.g. nasalis_l)\n"
    "  --paper-zones  colour the zones of the paper's conditions alone (no cut), like Fig. 4 left\n"
    "  --size      image width and height in pixels (default 768)\n";

struct Canvas {
  Image* img;
  void blend(int x, int y, glm::vec3 c, float a) {
    if (x < 0 || y < 0 || x >= img->width || y >= img->height) return;
    std::uint8_t* p = &img->rgba[(static_cast<size_t>(y) * img->width + x) * 4];
    for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(p[k] * (1 - a) + 255.0f * c[k] * a));
  }
  void disc(glm::vec2 c, float r, glm::vec3 col, float a) {
    for (int y = static_cast<int>(c.y - r); y <= static_cast<int>(c.y + r) + 1; ++y)
      for (int x = static_cast<int>(c.x - r); x <= static_cast<int>(c.x + r) + 1; ++x)
        if (glm::length(glm::vec2(x + 0.5f, y + 0.5f) - c) <= r) blend(x, y, col, a);
  }
  void line(glm::vec2 a, glm::vec2 b, glm::vec3 col, float width) {
    const float len = glm::length(b - a);
    const int steps = std::max(1, static_cast<int>(len * 2));
    for (int i = 0; i <= steps; ++i) disc(a + (b - a) * (static_cast<float>(i) / steps), width, col, 1.0f);
  }
  void arrow(glm::vec2 from, glm::vec2 to, glm::vec3 col) {
    line(from, to, col, 1.2f);
    const glm::vec2 d = glm::length(to - from) > 0 ? glm::normalize(to - from) : glm::vec2(1, 0);
    const glm::vec2 n(-d.y, d.x);
    const float h = 9.0f;
    line(to, to - d * h + n * (h * 0.5f), col, 1.2f);
    line(to, to - d * h - n * (h * 0.5f), col, 1.2f);
  }
};

glm::vec3 hue(int i, int n) {
  const float h = std::fmod(static_cast<float>(i) * 0.618034f, 1.0f) * 6.0f;
  const float x = 1.0f - std::abs(std::fmod(h, 2.0f) - 1.0f);
  glm::vec3 c = h < 1 ? glm::vec3(1, x, 0) : h < 2 ? glm::vec3(x, 1, 0) : h < 3 ? glm::vec3(0, 1, x)
              : h < 4 ? glm::vec3(0, x, 1) : h < 5 ? glm::vec3(x, 0, 1) : glm::vec3(1, 0, x);
  (void)n;
  return 0.25f + 0.75f * c;
}

}  // namespace

int cli_muscles(const Args& args) {
  ParsedArgs a;
  const std::vector<OptionSpec> specs = {{"image", true}, {"variant", true}, {"muscle", true},      {"size", true},
                                         {"yaw", true},   {"pitch", true},   {"paper-zones", false}, {"quiet", false}};
  if (int code = 0; !parse_command(args, specs, kUsage, 0, 1, {"image"}, &a, &code)) return code;
  RigOptions options;
  const std::string variant = a.get_or("variant", "corrected");
  if (variant == "paper")
    options.variant = MuscleVariant::kPaper;
  else if (variant != "corrected")
    return report_usage_error(Status::error(Errc::kInvalidArgument, "--variant must be corrected or paper, not '" + variant + "'"));
  long long size = 768;
  if (a.has("size"))
    if (Status s = parse_int_option(a, "size", 64, 8192, &size); !s) return report_usage_error(s);
  RenderOptions ro;
  ro.width = ro.height = static_cast<int>(size);
  if (a.has("yaw"))
    if (Status s = parse_double_option(a, "yaw", &ro.camera.yaw_deg); !s) return report_usage_error(s);
  if (a.has("pitch"))
    if (Status s = parse_double_option(a, "pitch", &ro.camera.pitch_deg); !s) return report_usage_error(s);

  const std::string face_path = a.positional.empty() ? default_face_path() : a.positional[0];
  Face face;
  std::vector<std::string> warnings;
  if (Status s = load_face(face_path, FaceLoadOptions{}, &face, &warnings); !s) return report_error(s);
  for (const std::string& w : warnings) report_warning(w);
  Rig rig;
  if (Status s = build_rig(face, options, &rig); !s) return report_error(s);

  Image img;
  Renderer renderer;
  if (Status s = renderer.init(face, ro); !s) return report_error(s);
  if (Status s = renderer.render(fba::MeshPositions(face.meshes.size()), &img); !s) return report_error(s);
  const Camera& cam = renderer.camera();
  auto project = [&](glm::vec3 p, bool* visible) {
    const glm::vec4 c = cam.view_projection * glm::vec4(p, 1.0f);
    if (visible) *visible = c.w > 0;
    const glm::vec2 ndc = glm::vec2(c) / c.w;
    return glm::vec2((ndc.x * 0.5f + 0.5f) * ro.width, (0.5f - ndc.y * 0.5f) * ro.height);
  };
  const Mesh& skin = face.meshes[rig.skin_mesh];
  std::vector<glm::vec3> normals = skin.normals;
  if (normals.size() != skin.positions.size()) {
    Mesh copy = skin;
    compute_normals(copy);
    normals = copy.normals;
  }
  auto facing = [&](std::uint32_t v) { return glm::dot(normals[v], cam.eye - skin.positions[v]) > 0.0f; };

  const std::string filter = a.get_or("muscle", "");
  const bool paper_zones = a.has("paper-zones");
  Canvas canvas{&img};
  const float dot = std::max(1.5f, static_cast<float>(size) / 300.0f);
  int drawn = 0;
  if (!a.has("quiet"))
    std::printf("%-28s %6s %6s  %s\n", "muscle field", "zone", "paper", "key points (AP IP RP | SJ SN EP)");
  for (size_t i = 0; i < rig.muscles.size(); ++i) {
    const MuscleInstance& mi = rig.muscles[i];
    const DisplacementField& f = rig.fields[mi.field];
    const MuscleDef& def = muscle_table(options.variant)[mi.def];
    if (!filter.empty() && f.name.find(filter) == std::string::npos) continue;
    ++drawn;
    const glm::vec3 col = hue(static_cast<int>(i), static_cast<int>(rig.muscles.size()));
    const auto& zone = paper_zones ? mi.paper_zone : f.parts[0].vertices;
    for (std::uint32_t v : zone)
      if (facing(v)) canvas.disc(project(skin.positions[v], nullptr), dot, col, 0.75f);
    if (!a.has("quiet"))
      std::printf("%-28s %6zu %6zu  %s | %s | %s\n", f.name.c_str(), f.parts[0].vertices.size(), mi.paper_zone.size(),
                  to_string(def.key[0]).c_str(), to_string(def.key[1]).c_str(), to_string(def.key[2]).c_str());
  }
  // Arrows and ellipses on top of all zones.
  for (size_t i = 0; i < rig.muscles.size(); ++i) {
    const MuscleInstance& mi = rig.muscles[i];
    if (!filter.empty() && rig.fields[mi.field].name.find(filter) == std::string::npos) continue;
    const glm::vec3 col = hue(static_cast<int>(i), static_cast<int>(rig.muscles.size()));
    if (mi.kind == MuscleKind::kLinear) {
      const glm::vec2 ap = project(glm::vec3(mi.linear.attachment), nullptr);
      const glm::vec2 ip = project(glm::vec3(mi.linear.insertion), nullptr);
      canvas.disc(ap, dot * 1.8f, glm::vec3(1.0f), 1.0f);
      canvas.arrow(ap, ip, col * 0.6f);
    } else if (mi.half != SphincterHalf::kLower) {
      const SphincterMuscle& s = mi.sphincter;
      glm::vec2 prev{};
      for (int k = 0; k <= 72; ++k) {
        const double t = 2 * 3.14159265358979 * k / 72;
        const glm::vec2 q = project(glm::vec3(s.epicenter + s.a * std::cos(t) * s.u + s.b * std::sin(t) * s.v), nullptr);
        if (k) canvas.line(prev, q, col * 0.6f, 1.0f);
        prev = q;
      }
      canvas.disc(project(glm::vec3(s.epicenter), nullptr), dot * 1.8f, glm::vec3(1.0f), 1.0f);
    }
  }
  if (drawn == 0) return report_error(Status::error(Errc::kInvalidArgument, "no muscle field matches '" + filter + "'"));
  if (Status s = write_png(a.get_or("image", ""), img); !s) return report_error(s);
  if (!a.has("quiet")) {
    for (const std::string& n : rig.notes) std::printf("note: %s\n", n.c_str());
    for (int n = 3; n <= kNumFaps; ++n)
      if (!rig.drives[n - 1].note.empty()) std::printf("drive %d: %s\n", n, rig.drives[n - 1].note.c_str());
    std::printf("wrote %s (%d muscle fields, %s key points)\n", a.get_or("image", "").c_str(), drawn, variant.c_str());
  }
  return 0;
}

}  // namespace fba::player
