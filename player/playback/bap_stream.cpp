// Based on: see bap_stream.h (spec §3.3/§4.1: VREng's 3.2 files carry 186 flags
// and value/555 deg; §1.1: extension BAPs are body-defined).
#include "player/playback/bap_stream.h"

namespace fba::player {

BapStreamUnits bap_stream_units(const codec::BapTextLayout* layout, std::optional<BapDialect> forced) {
  BapStreamUnits out;
  BapDialect own = BapDialect::kMpeg4;
  if (layout) {
    out.version = layout->version;
    own = bap_dialect_of_layout(layout->version, layout->mask_flags);
  }
  out.dialect = forced ? *forced : own;
  out.recognised = !forced;
  out.units = bap_units(out.dialect, out.version);
  const std::string at = layout ? layout->file + ":" + std::to_string(layout->first_mask_line) : "";
  if (!forced && own == BapDialect::kVreng)
    out.warnings.push_back(at + ": a " + layout->version + " header over " + std::to_string(layout->mask_flags) +
                           "-flag mask lines is VREng's: read as VREng 3.2 (value/555 deg, translations value/300 m); "
                           "use --bap-dialect to override");
  if (forced && *forced == BapDialect::kVreng && own == BapDialect::kMpeg4) {
    if (!layout)
      out.warnings.push_back("--bap-dialect vreng on a binary .fba stream (VREng writes only .bap text): read as asked");
    else if (layout->version == "3.2" && layout->mask_flags == kNumBaps)
      out.warnings.push_back(at + ": --bap-dialect vreng on a 296-flag 3.2 file (VREng writes 186 flags): read as asked");
  }
  return out;
}

void note_extension_baps(const BapValues& values, std::int64_t frame, ExtensionBapUse* use) {
  for (int n = kNumBapsV31 + 1; n <= kNumBaps; ++n) {
    std::int64_t& first = use->first_frame[static_cast<std::size_t>(n - kNumBapsV31 - 1)];
    if (first < 0 && values[static_cast<std::size_t>(n - 1)] != 0) first = frame;
  }
}

std::string unmapped_extension_warning(const ExtensionBapUse& use, const BodyRig& rig, const std::string& stream) {
  BapValues set{};
  for (int n = kNumBapsV31 + 1; n <= kNumBaps; ++n)
    if (use.first_frame[static_cast<std::size_t>(n - kNumBapsV31 - 1)] >= 0) set[static_cast<std::size_t>(n - 1)] = 1;
  const std::vector<int> unmapped = rig.unmapped_extension_baps(set);
  if (unmapped.empty()) return "";
  std::string list;
  for (std::size_t i = 0; i < unmapped.size(); ++i) {
    if (i == 8) {
      list += ", ... (" + std::to_string(unmapped.size()) + " in all)";
      break;
    }
    const int n = unmapped[i];
    list += (i ? ", " : "") + std::to_string(n) + " (frame " +
            std::to_string(use.first_frame[static_cast<std::size_t>(n - kNumBapsV31 - 1)]) + ")";
  }
  return stream + ": extension BAP" + (unmapped.size() > 1 ? "s " : " ") + list + (unmapped.size() > 1 ? " are" : " is") +
         " set but body '" + rig.body().name +
         "' defines no meaning for " + (unmapped.size() > 1 ? "them" : "it") +
         " (extras.mpeg4.body.extension_baps); " + (unmapped.size() > 1 ? "they are" : "it is") + " ignored";
}

}  // namespace fba::player
