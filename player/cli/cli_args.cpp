#include "player/cli/cli_args.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace fba::player {

std::optional<std::string> ParsedArgs::get(const std::string& name) const {
  auto it = values.find(name);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

std::string ParsedArgs::get_or(const std::string& name, const std::string& fallback) const {
  auto v = get(name);
  return v ? *v : fallback;
}

Status parse_args(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs,
                  ParsedArgs* out) {
  *out = ParsedArgs{};
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      out->flags["help"] = true;
      continue;
    }
    if (a.size() < 2 || a[0] != '-' || a == "-") {
      out->positional.push_back(a);
      continue;
    }
    std::string name, value;
    bool has_value = false;
    const OptionSpec* spec = nullptr;
    if (a.rfind("--", 0) == 0) {
      name = a.substr(2);
      if (auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        has_value = true;
      }
      for (const OptionSpec& s : specs)
        if (s.name == name) spec = &s;
    } else {
      const std::string short_name = a.substr(1);
      for (const OptionSpec& s : specs)
        if (!s.short_name.empty() && s.short_name == short_name) spec = &s;
      if (spec) name = spec->name;
    }
    if (!spec) return Status::error(Errc::kInvalidArgument, "unknown option " + a);
    if (spec->takes_value) {
      if (!has_value) {
        if (i + 1 >= args.size())
          return Status::error(Errc::kInvalidArgument, "option --" + name + " needs a value");
        value = args[++i];
      }
      out->values[name] = value;
    } else {
      if (has_value)
        return Status::error(Errc::kInvalidArgument, "option --" + name + " takes no value");
      out->flags[name] = true;
    }
  }
  return Status::success();
}

Status parse_int_option(const ParsedArgs& a, const std::string& name, long long min, long long max,
                        long long* out) {
  auto v = a.get(name);
  if (!v) return Status::success();
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || errno == ERANGE || x < min || x > max)
    return Status::error(Errc::kInvalidArgument, "option --" + name + " needs an integer in " +
                                                     std::to_string(min) + ".." + std::to_string(max) +
                                                     ", got '" + *v + "'");
  *out = x;
  return Status::success();
}

Status parse_double_option(const ParsedArgs& a, const std::string& name, double* out) {
  auto v = a.get(name);
  if (!v) return Status::success();
  char* end = nullptr;
  const double x = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || !std::isfinite(x))
    return Status::error(Errc::kInvalidArgument,
                         "option --" + name + " needs a number, got '" + *v + "'");
  *out = x;
  return Status::success();
}

}  // namespace fba::player
