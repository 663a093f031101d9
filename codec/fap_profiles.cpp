#include "codec/fap_profiles.h"

#include <cmath>

#include "codec/fap_text.h"

namespace fba::codec {
namespace {

int profile_count(ProfileKind kind) {
  return kind == ProfileKind::kViseme ? kNumVisemes : kNumExpressions;
}

FapProfile* profile_at(ProfileKind kind, HighLevelTable* table, int k) {
  return kind == ProfileKind::kViseme ? &table->visemes[k] : &table->expressions[k];
}

const char* profile_name(ProfileKind kind, int k) {
  return kind == ProfileKind::kViseme ? viseme_name(k) : expression_name(k);
}

}  // namespace

Status load_fap_profiles(const std::string& path, ProfileKind kind, HighLevelTable* table,
                         std::vector<std::string>* warnings) {
  FapTextReader reader;
  if (Status s = reader.open(path); !s) return s;
  // Read into a copy so that an error leaves the caller's table unchanged.
  HighLevelTable result = *table;
  const int count = profile_count(kind);
  FapFrame frame;
  while (reader.next_frame(&frame)) {
    const std::int64_t k = frame.frame_number;
    if (k < 0 || k >= count)
      return Status::error(Errc::kOutOfRange,
                           path + ": frame " + std::to_string(k) + ": not a " +
                               (kind == ProfileKind::kViseme ? "viseme (0..14)" : "expression (0..6)"));
    if (frame.mask[0] || frame.mask[1])
      return Status::error(Errc::kSyntax, path + ": frame " + std::to_string(k) +
                                              ": a profile holds low-level FAPs only, not FAP 1/2");
    FapProfile* p = profile_at(kind, &result, static_cast<int>(k));
    p->name = profile_name(kind, static_cast<int>(k));
    p->value.fill(0.0);
    for (int i = 2; i < kNumFaps; ++i)
      if (frame.mask[i]) p->value[i] = frame.value[i];
  }
  if (!reader.status()) return reader.status();
  if (warnings) *warnings = reader.warnings();
  *table = result;
  return Status::success();
}

Status save_fap_profiles(const std::string& path, ProfileKind kind, const HighLevelTable& table) {
  FapTextWriter writer;
  const char* what = kind == ProfileKind::kViseme ? "viseme profiles (frame k = viseme_select k)"
                                                  : "expression profiles (frame k = expression_select k)";
  if (Status s = writer.open(path, kind == ProfileKind::kViseme ? "visemes" : "expressions", 1.0, what); !s)
    return s;
  HighLevelTable copy = table;
  for (int k = 1; k < profile_count(kind); ++k) {
    const FapProfile& p = *profile_at(kind, &copy, k);
    FapFrame frame;
    frame.frame_number = k;
    for (int i = 2; i < kNumFaps; ++i) {
      const double v = std::round(p.value[i]);
      if (v != 0.0) frame.set(i + 1, static_cast<std::int32_t>(v));
    }
    if (Status s = writer.write(frame); !s) return s;
  }
  return writer.finish();
}

}  // namespace fba::codec
