// fbaplayer: play, convert and check MPEG-4 FAP streams. See README.md.
#include <cstdio>
#include <cstring>
#include <string>

#include "player/cli/cli.h"

namespace fba::player {

const std::vector<Command>& commands() {
  static const std::vector<Command> kCommands = {
      {"render", "play a FAP stream on a face: PNG frames, contact sheet, MP4 video", cli_render},
      {"play", "watch a stream in a window, in sync with its sound; also live from stdin or TCP", cli_play},
      {"info", "describe a .fap/.bap/.fba stream (frames, rate, FAPs used, ranges); --json for batch pre-checks", cli_info},
      {"convert", "rewrite a .fap/.bap file canonically (version 2.1 / 3.2)", cli_convert},
      {"conform", "decode every stream of a folder, compare with reference decodes, animate on a face", cli_conform},
      {"eval", "FAP fidelity table of a face: does every FAP move its FP as the standard says", cli_eval},
      {"sheet", "contact sheet of the 6 expressions and 6 visemes on faces (PNG)", cli_sheet},
      {"decode", "decode a binary .fba stream to .fap (and .bap) text", cli_decode},
      {"encode", "encode .fap (and .bap) text as a binary .fba stream", cli_encode},
      {"export", "a stream on a face as a glTF 2.0 animation (morph targets + skin), .glb/.gltf", cli_export},
      {"muscles", "draw the face's muscles (zones, AP->IP arrows, sphincters) like the paper's Fig. 3", cli_muscles},
      {"body", "describe a skinned body (H-Anim joints, meshes); import MakeHuman, write .glb", cli_body},
      {"face", "describe a face (meshes, roles, FPs, FAPU); place FPs, draw them, convert to .glb", cli_face},
  };
  return kCommands;
}

int report_error(const Status& s) {
  std::fprintf(stderr, "error: %s\n", s.message.c_str());
  return 1;
}

int report_usage_error(const Status& s) {
  std::fprintf(stderr, "error: %s\n", s.message.c_str());
  return 2;
}

void report_warning(const std::string& message) {
  std::fprintf(stderr, "warning: %s\n", message.c_str());
}

}  // namespace fba::player

namespace {

void print_usage(FILE* out) {
  std::fprintf(out, "usage: fbaplayer COMMAND [options]   (fbaplayer COMMAND --help for details)\n\ncommands:\n");
  for (const auto& c : fba::player::commands()) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return 0;
  }
  for (const auto& c : fba::player::commands()) {
    if (name == c.name) return c.run(fba::player::Args(argv + 2, argv + argc));
  }
  std::fprintf(stderr, "error: unknown command '%s'\n", name.c_str());
  print_usage(stderr);
  return 2;
}
