#include "player/cli/cli_body_options.h"

#include "player/cli/cli.h"
#include "player/cli/cli_common.h"

namespace fba::player {

std::vector<OptionSpec> with_body_options(std::vector<OptionSpec> specs, unsigned which) {
  if (which & kOptBody) specs.push_back({"body", true});
  if (which & kOptBap) specs.push_back({"bap", true});
  if (which & kOptConvention) specs.push_back({"bap-convention", true});
  if (which & kOptDialect) specs.push_back({"bap-dialect", true});
  return specs;
}

Status parse_body_options(const ParsedArgs& a, BodyOptions* out) {
  *out = BodyOptions{};
  out->body = a.get_or("body", "");
  out->bap = a.get_or("bap", "");
  const auto convention = parse_bap_convention(a.get_or("bap-convention", "visage"));
  if (!convention) return Status::error(Errc::kInvalidArgument, "--bap-convention must be visage, greta or vreng");
  out->convention = *convention;
  if (auto d = a.get("bap-dialect")) {
    out->dialect = parse_bap_dialect(*d);
    if (!out->dialect) return Status::error(Errc::kInvalidArgument, "--bap-dialect must be mpeg4 or vreng");
  }
  return Status::success();
}

Status load_body_rig(const BodyOptions& options, const codec::BapTextLayout* layout, Body* body, BodyRig* rig,
                     BapStreamUnits* units) {
  std::vector<std::string> notes;
  if (Status s = load_body(options.body.empty() ? default_body_path() : options.body, body, &notes); !s.ok()) return s;
  *units = bap_stream_units(layout, options.dialect);
  return rig->init(*body, options.convention, units->units);
}

}  // namespace fba::player
