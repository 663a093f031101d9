#include "codec/stream_compare.h"

#include "codec/bap_text.h"
#include "codec/fap_source.h"
#include "codec/fap_text.h"

namespace fba::codec {
namespace {

std::string frame_prefix(std::int64_t n) { return "frame " + std::to_string(n) + ": "; }

// First difference between two FAP frames, or "".
std::string diff_fap(const FapFrame& want, const FapFrame& got) {
  const std::string at = frame_prefix(want.frame_number);
  if (want.frame_number != got.frame_number)
    return at + "frame number: expected " + std::to_string(want.frame_number) + ", got " +
           std::to_string(got.frame_number);
  for (int n = 1; n <= kNumFaps; ++n) {
    if (want.has(n) != got.has(n))
      return at + "FAP " + std::to_string(n) + " " + fap_info(n).name + ": expected " +
             (want.has(n) ? "present" : "absent") + ", got " + (got.has(n) ? "present" : "absent");
  }
  if (want.has(1) && !(want.viseme == got.viseme)) {
    const Viseme& a = want.viseme;
    const Viseme& b = got.viseme;
    return at + "FAP 1 viseme: expected " + std::to_string(a.viseme_select1) + " " + std::to_string(a.viseme_select2) +
           " " + std::to_string(a.viseme_blend) + " " + std::to_string(a.viseme_def) + ", got " +
           std::to_string(b.viseme_select1) + " " + std::to_string(b.viseme_select2) + " " +
           std::to_string(b.viseme_blend) + " " + std::to_string(b.viseme_def);
  }
  if (want.has(2) && !(want.expression == got.expression)) {
    const Expression& a = want.expression;
    const Expression& b = got.expression;
    auto text = [](const Expression& e) {
      return std::to_string(e.expression_select1) + " " + std::to_string(e.expression_intensity1) + " " +
             std::to_string(e.expression_select2) + " " + std::to_string(e.expression_intensity2) + " " +
             std::to_string(e.init_face) + " " + std::to_string(e.expression_def);
    };
    return at + "FAP 2 expression: expected " + text(a) + ", got " + text(b);
  }
  for (int n = 3; n <= kNumFaps; ++n) {
    if (want.has(n) && want.get(n) != got.get(n))
      return at + "FAP " + std::to_string(n) + " " + fap_info(n).name + ": expected " + std::to_string(want.get(n)) +
             ", got " + std::to_string(got.get(n));
  }
  return "";
}

std::string diff_bap(const BapFrame& want, const BapFrame& got) {
  const std::string at = frame_prefix(want.frame_number);
  if (want.frame_number != got.frame_number)
    return at + "frame number: expected " + std::to_string(want.frame_number) + ", got " +
           std::to_string(got.frame_number);
  for (int n = 1; n <= kNumBaps; ++n) {
    if (want.has(n) != got.has(n))
      return at + "BAP " + std::to_string(n) + ": expected " + (want.has(n) ? "present" : "absent") + ", got " +
             (got.has(n) ? "present" : "absent");
    if (want.has(n) && want.get(n) != got.get(n))
      return at + "BAP " + std::to_string(n) + ": expected " + std::to_string(want.get(n)) + ", got " +
             std::to_string(got.get(n));
  }
  return "";
}

}  // namespace

StreamComparison compare_with_reference(const std::string& stream, const std::string& expected_fap,
                                        const std::string& expected_bap) {
  StreamComparison r;
  FapSource source;
  if (Status s = source.open(stream); !s.ok()) {
    r.status = s;
    return r;
  }
  FapTextReader fap_ref;
  BapTextReader bap_ref;
  if (!expected_fap.empty()) {
    if (Status s = fap_ref.open(expected_fap); !s.ok()) {
      r.status = s;
      return r;
    }
  }
  if (!expected_bap.empty()) {
    if (Status s = bap_ref.open(expected_bap); !s.ok()) {
      r.status = s;
      return r;
    }
  }
  StreamFrame frame;
  FapFrame want_fap;
  BapFrame want_bap;
  while (source.next(&frame)) {
    ++r.frames;
    if (!expected_fap.empty() && frame.has_fap) {
      if (!fap_ref.next_frame(&want_fap)) {
        if (!fap_ref.status().ok()) {
          r.status = fap_ref.status();
          return r;
        }
        r.first_difference = frame_prefix(frame.frame_number) + "the stream has more FAP frames than " + expected_fap +
                             " (" + std::to_string(fap_ref.frames_read()) + ")";
        return r;
      }
      r.first_difference = diff_fap(want_fap, frame.fap);
      if (!r.first_difference.empty()) return r;
    }
    if (!expected_bap.empty() && frame.has_bap) {
      if (!bap_ref.next_frame(&want_bap)) {
        if (!bap_ref.status().ok()) {
          r.status = bap_ref.status();
          return r;
        }
        r.first_difference = frame_prefix(frame.frame_number) + "the stream has more BAP frames than " + expected_bap +
                             " (" + std::to_string(bap_ref.frames_read()) + ")";
        return r;
      }
      r.first_difference = diff_bap(want_bap, frame.bap);
      if (!r.first_difference.empty()) return r;
    }
  }
  if (!source.status().ok()) {
    r.status = source.status();
    return r;
  }
  if (!expected_fap.empty() && fap_ref.next_frame(&want_fap)) {
    r.first_difference = "the stream ended after " + std::to_string(r.frames) + " frames; " + expected_fap +
                         " continues with frame " + std::to_string(want_fap.frame_number);
    return r;
  }
  if (!expected_fap.empty() && !fap_ref.status().ok()) {
    r.status = fap_ref.status();
    return r;
  }
  if (!expected_bap.empty() && bap_ref.next_frame(&want_bap)) {
    r.first_difference = "the stream ended after " + std::to_string(r.frames) + " frames; " + expected_bap +
                         " continues with frame " + std::to_string(want_bap.frame_number);
    return r;
  }
  if (!expected_bap.empty() && !bap_ref.status().ok()) {
    r.status = bap_ref.status();
    return r;
  }
  r.match = true;
  return r;
}

}  // namespace fba::codec
