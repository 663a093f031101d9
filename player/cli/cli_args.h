// A small command-line option parser shared by the sub-commands.
//
// Options are "--name value" or "--name=value" or boolean "--flag"; everything
// else is positional. Unknown options are errors (so typos never pass silently).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fba/standard/status.h"

namespace fba::player {

struct OptionSpec {
  std::string name;   // without "--", e.g. "face"
  bool takes_value;   // false: a boolean flag
  std::string short_name = "";  // e.g. "o" for -o
};

struct ParsedArgs {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;  // options given with a value
  std::map<std::string, bool> flags;          // boolean flags given

  bool has(const std::string& name) const { return values.count(name) || flags.count(name); }
  std::optional<std::string> get(const std::string& name) const;
  std::string get_or(const std::string& name, const std::string& fallback) const;
};

// Parses args against specs. "--help"/"-h" is always accepted as a flag named "help".
Status parse_args(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs,
                  ParsedArgs* out);

// Integer / float option values with a clear error naming the option.
Status parse_int_option(const ParsedArgs& a, const std::string& name, long long min, long long max,
                        long long* out);
Status parse_double_option(const ParsedArgs& a, const std::string& name, double* out);

}  // namespace fba::player
