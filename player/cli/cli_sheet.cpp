// fbaplayer sheet FACE... -o OUT.png: the expression/viseme contact sheet of
// issue 6 (like the paper's Fig. 8): per face one row of neutral, the 6
// expressions of FAP 2 at full intensity and 6 visemes of FAP 1 at full blend.
#include <cstdio>
#include <limits>
#include <string>

#include "codec/fap_profiles.h"
#include "fba/mapping/animate.h"
#include "fba/standard/high_level_faps.h"
#include "fba/mapping/build_rig.h"
#include "fba/rig/rig.h"
#include "player/cli/cli.h"
#include "player/cli/cli_args.h"
#include "player/cli/cli_common.h"
#include "player/render/contact_sheet.h"
#include "player/io/face_io.h"
#include "player/render/png.h"
#include "player/render/renderer.h"

namespace fba::player {
namespace {

constexpr const char* kUsage =
    "usage: fbaplayer sheet FACE... -o OUT.png [--size PX] [--expressions FILE] [--visemes FILE]\n"
    "  One row per face: neutral, the 6 expressions (FAP 2, intensity 63: joy sadness\n"
    "  anger fear disgust surprise) and 6 visemes (FAP 1, blend 63: PP FF aa E oh ou),\n"
    "  rendered front on. --size: cell size in pixels (default 256). --expressions /\n"
    "  --visemes: profile tables (.fap, frame k = profile k) replacing the defaults.\n";

constexpr int kSheetVisemes[] = {1, 2, 10, 11, 13, 14};  // PP FF aa E oh ou

struct Cell {
  std::string label;
  FapValues values;
};

std::vector<Cell> sheet_cells(const HighLevelTable& table) {
  std::vector<Cell> cells;
  Cell neutral;
  neutral.label = "neutral";
  cells.push_back(neutral);
  for (int e = 1; e < kNumExpressions; ++e) {
    Cell c;
    c.label = expression_name(e);
    c.values.expression = Expression{e, kMaxBlend, 0, 0, 0, 0};
    add_high_level_faps(table, &c.values);
    cells.push_back(c);
  }
  for (int v : kSheetVisemes) {
    Cell c;
    c.label = std::string("viseme ") + viseme_name(v);
    c.values.viseme = Viseme{v, 0, kMaxBlend, 0};
    add_high_level_faps(table, &c.values);
    cells.push_back(c);
  }
  return cells;
}

}  // namespace

int cli_sheet(const Args& args) {
  ParsedArgs a;
  const std::vector<OptionSpec> specs = {{"output", true, "o"}, {"size", true}, {"expressions", true}, {"visemes", true}};
  if (int code = 0; !parse_command(args, specs, kUsage, 1, std::numeric_limits<std::size_t>::max(), {"output"}, &a, &code)) return code;
  long long size = 256;
  if (a.has("size"))
    if (Status s = parse_int_option(a, "size", 32, 2048, &size); !s) return report_usage_error(s);
  HighLevelTable table = default_high_level_table();
  if (auto p = a.get("expressions"))
    if (Status s = codec::load_fap_profiles(*p, codec::ProfileKind::kExpression, &table); !s) return report_error(s);
  if (auto p = a.get("visemes"))
    if (Status s = codec::load_fap_profiles(*p, codec::ProfileKind::kViseme, &table); !s) return report_error(s);

  const std::vector<Cell> cells = sheet_cells(table);
  const int columns = static_cast<int>(cells.size());
  const int rows = static_cast<int>(a.positional.size());
  ContactSheetOptions so;
  so.cells = columns * rows;
  so.columns = columns;
  so.gap = 4;
  so.max_width = columns * (static_cast<int>(size) + so.gap) + so.gap;
  ContactSheet sheet;
  if (Status s = sheet.init(so.cells, static_cast<int>(size), static_cast<int>(size), so); !s) return report_error(s);

  for (int r = 0; r < rows; ++r) {
    const std::string& path = a.positional[r];
    Face face;
    std::vector<std::string> warnings;
    if (Status s = load_face(path, FaceLoadOptions{}, &face, &warnings); !s) return report_error(s);
    for (const std::string& w : warnings) report_warning(w);
    Rig rig;
    if (Status s = build_rig(face, RigOptions{}, &rig); !s) return report_error(s);
    RenderOptions ro;
    ro.width = ro.height = static_cast<int>(size);
    ro.camera.margin = 1.25;
    Renderer renderer;
    if (Status s = renderer.init(face, ro); !s) return report_error(s);
    RigFrame frame = make_frame(rig);
    Image image;
    for (int c = 0; c < columns; ++c) {
      animate(rig, cells[c].values, &frame);
      if (Status s = renderer.render(frame.positions, &image); !s) return report_error(s);
      const std::string label = c == 0 ? face.name.empty() ? "neutral" : face.name : cells[c].label;
      sheet.add(static_cast<std::int64_t>(r) * columns + c, image, label);
    }
  }
  if (Status s = write_png(*a.get("output"), sheet.image()); !s) return report_error(s);
  std::printf("wrote %s (%d x %d): rows %d faces; columns:", a.get("output")->c_str(), sheet.image().width,
              sheet.image().height, rows);
  for (const Cell& c : cells) std::printf(" %s", c.label.c_str());
  std::printf("\n");
  return 0;
}

}  // namespace fba::player
