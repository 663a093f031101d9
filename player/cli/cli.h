// The fbaplayer sub-commands. Each lives in its own player/cli_<name>.cpp and
// returns the process exit code, which a batch can act on:
//   0  done (or skipped by --skip-existing: the outputs exist),
//   1  input rejected: a missing, unreadable or malformed input, an input the
//      command cannot use, an output that cannot be written (the same command
//      may work on the next input),
//   2  usage: unknown option, bad option value, wrong arguments (no input works).
// Only these functions print.
#pragma once

#include <string>
#include <vector>

#include "fba/standard/status.h"

namespace fba {
struct Body;
struct BapUnits;
}

namespace fba::player {

using Args = std::vector<std::string>;  // arguments after the sub-command name

struct Command {
  const char* name;
  const char* summary;  // one line for `fbaplayer --help`
  int (*run)(const Args& args);
};

// All sub-commands, in help order (player/cli/main.cpp).
const std::vector<Command>& commands();

int cli_render(const Args& args);
int cli_play(const Args& args);  // player/cli/cli_play.cpp
int cli_info(const Args& args);
int cli_convert(const Args& args);
int cli_conform(const Args& args);
int cli_eval(const Args& args);
int cli_sheet(const Args& args);
int cli_decode(const Args& args);
int cli_encode(const Args& args);
// `info` for a binary .fba stream (player/cli/cli_info_fba.cpp).
int cli_info_fba(const std::string& path);
int cli_export(const Args& args);
int cli_muscles(const Args& args);
int cli_face(const Args& args);
int cli_body(const Args& args);
// One BAP's use in a stream, for print_bap_ranges (player/cli_bap_info.cpp).
struct BapRange {
  long long min = 0, max = 0, frames = 0;
};
// Prints the BAPs used (frames > 0; ranges[n-1] for BAP n) with joint, axis and
// range in degrees / mm (at `units`: fba/body/bap_semantics.h), then the joints
// used and their DOFs, then the extension BAPs (187-296) the stream sets.
void print_bap_ranges(const std::vector<BapRange>& ranges, const BapUnits& units);
// `export ... -o X.bvh` and `export ... --body BODY -o X.glb` (player/cli_export_body.cpp).
int cli_export_body(const Args& args);
// `eval --body BODY` (player/cli/cli_eval_body.cpp).
int cli_eval_body(const Args& args);
// A body .glb, or a MakeHuman folder imported (player/cli_body.cpp).
Status load_body(const std::string& path, Body* body, std::vector<std::string>* notes);

// Prints "error: <message>" to stderr and returns 1 (input rejected).
int report_error(const Status& s);
// Prints "error: <message>" to stderr and returns 2 (usage).
int report_usage_error(const Status& s);

// Warnings go to stderr as "warning: <message>".
void report_warning(const std::string& message);

}  // namespace fba::player
