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

// Prints "error: <message>" to stderr and returns 1 (input rejected).
int report_error(const Status& s);
// Prints "error: <message>" to stderr and returns 2 (usage).
int report_usage_error(const Status& s);

// Warnings go to stderr as "warning: <message>".
void report_warning(const std::string& message);

}  // namespace fba::player
