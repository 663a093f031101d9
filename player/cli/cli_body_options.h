// The options of the commands that play BAPs, parsed in one place (render,
// export, eval --body, body, conform, info, convert, encode):
//   --body BODY                       a skinned body (.glb, or a MakeHuman folder)
//   --bap X.bap                       a .bap played with a .fap
//   --bap-convention visage|greta|vreng  BAP axes and order (fba/body/bap_semantics.h)
//   --bap-dialect mpeg4|vreng         the unit of the .bap values; default: recognised
//                                     from the file (player/playback/bap_stream.h)
// A bad value is a usage error (exit code 2).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fba/body/bap_semantics.h"
#include "fba/body/body_rig.h"
#include "player/cli/cli_args.h"
#include "player/playback/bap_stream.h"

namespace fba::player {

enum BodyOptionSet : unsigned { kOptBody = 1u, kOptBap = 2u, kOptConvention = 4u, kOptDialect = 8u };

// `specs` with the options of `which` appended.
std::vector<OptionSpec> with_body_options(std::vector<OptionSpec> specs, unsigned which);

struct BodyOptions {
  std::string body;  // --body as given, "" when not
  std::string bap;   // --bap as given, "" when not
  BapConvention convention = BapConvention::kVisage;
  std::optional<BapDialect> dialect;  // --bap-dialect; nullopt: recognised from the file
};

// Errors: kInvalidArgument naming the option and its choices (usage).
Status parse_body_options(const ParsedArgs& a, BodyOptions* out);

// Loads the body (options.body, else the bundled one) and sets up its rig for
// a stream whose .bap layout is `layout` (nullptr for .fba): the units follow
// the dialect (options.dialect, else recognised). *units gets the dialect and
// the warnings to print. `body` must outlive `rig`.
// Errors: those of load_body and BodyRig::init.
Status load_body_rig(const BodyOptions& options, const codec::BapTextLayout* layout, Body* body, BodyRig* rig,
                     BapStreamUnits* units);

}  // namespace fba::player
