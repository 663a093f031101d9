// Based on: shared/spec/mpeg4-fba.md §4.1 (text headers: "2.x" FAP, "3.x" BAP)
// and §5.1 (binary streams start with the fba_object start code).
#include "codec/fap_source.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "codec/bap_text.h"
#include "codec/fap_text.h"
#include "codec/fba_decoder.h"

namespace fba::codec {

Status sniff_stream_kind(const std::string& path, StreamKind* kind) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status::error(Errc::kIoError, path + ": cannot open: " + std::strerror(errno));
  unsigned char head[4096];
  const size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  return sniff_stream_bytes(head, n, path, kind);
}

Status sniff_stream_bytes(const unsigned char* head, size_t n, const std::string& path, StreamKind* kind) {
  if (n >= 4 && head[0] == 0 && head[1] == 0 && head[2] == 1 && (head[3] == 0xBA || head[3] == 0x01)) {
    *kind = StreamKind::kFba;
    return Status::success();
  }
  // Text: the first token outside comments is the version ("2.x" FAP, "3.x" BAP).
  size_t i = 0;
  while (i < n) {
    const unsigned char c = head[i];
    if (c == '#') {
      while (i < n && head[i] != '\n') ++i;
    } else if (std::isspace(c)) {
      ++i;
    } else {
      break;
    }
  }
  if (i < n && head[i] == '3') {
    *kind = StreamKind::kBapText;
    return Status::success();
  }
  if (i < n && (std::isdigit(head[i]) || head[i] == '.')) {
    *kind = StreamKind::kFapText;  // the FAP reader judges the version
    return Status::success();
  }
  if (n == 0) return Status::error(Errc::kSyntax, path + ": empty file");
  return Status::error(Errc::kSyntax, path + ": neither a .fap/.bap text file nor a binary .fba stream");
}

FapSource::FapSource() = default;
FapSource::~FapSource() = default;

Status FapSource::open(const std::string& path, const std::string& bap_path) {
  status_ = sniff_stream_kind(path, &kind_);
  if (!status_) return status_;
  if (!bap_path.empty() && kind_ != StreamKind::kFapText)
    return status_ = Status::error(Errc::kInvalidArgument,
                                   bap_path + ": a .bap can only be paired with a .fap text stream");
  switch (kind_) {
    case StreamKind::kFba: {
      fba_ = std::make_unique<FbaDecoder>();
      status_ = fba_->open_file(path);
      if (!status_) return status_;
      have_pending_ = fba_->next_frame(&pending_);
      if (!have_pending_ && !fba_->status()) return status_ = fba_->status();
      frame_rate_ = fba_->frame_rate();
      has_fap_ = !have_pending_ || pending_.has_fap;  // best knowledge from the first plane
      has_bap_ = have_pending_ && pending_.has_bap;
      frame_count_ = -1;
      return status_;
    }
    case StreamKind::kBapText: {
      bap_text_ = std::make_unique<BapTextReader>();
      status_ = bap_text_->open(path);
      if (!status_) return status_;
      frame_rate_ = bap_text_->header().frame_rate;
      frame_count_ = bap_text_->header().frame_count;
      has_bap_ = true;
      bap_done_ = false;
      return status_;
    }
    case StreamKind::kFapText: {
      fap_text_ = std::make_unique<FapTextReader>();
      status_ = fap_text_->open(path);
      if (!status_) return status_;
      frame_rate_ = fap_text_->header().frame_rate;
      frame_count_ = fap_text_->header().frame_count;
      has_fap_ = true;
      fap_done_ = false;
      if (!bap_path.empty()) {
        StreamKind bk;
        status_ = sniff_stream_kind(bap_path, &bk);
        if (!status_) return status_;
        if (bk != StreamKind::kBapText)
          return status_ = Status::error(Errc::kInvalidArgument, bap_path + ": not a .bap text file");
        bap_text_ = std::make_unique<BapTextReader>();
        status_ = bap_text_->open(bap_path);
        if (!status_) return status_;
        has_bap_ = true;
        bap_done_ = false;
        if (bap_text_->header().frame_count > frame_count_) frame_count_ = bap_text_->header().frame_count;
      }
      return status_;
    }
  }
  return status_;
}

bool FapSource::next(StreamFrame* out) {
  if (!status_) return false;
  if (kind_ == StreamKind::kFba) {
    if (have_pending_) {
      *out = pending_;
      have_pending_ = false;
      return true;
    }
    if (fba_->next_frame(out)) return true;
    status_ = fba_->status();
    return false;
  }
  return next_text(out);
}

bool FapSource::next_text(StreamFrame* out) {
  if (!fap_done_ && !fap_ready_) {
    fap_ready_ = fap_text_->next_frame(&fap_next_);
    if (!fap_ready_) {
      fap_done_ = true;
      if (!fap_text_->status()) {
        status_ = fap_text_->status();
        return false;
      }
    }
  }
  if (!bap_done_ && !bap_ready_) {
    bap_ready_ = bap_text_->next_frame(&bap_next_);
    if (!bap_ready_) {
      bap_done_ = true;
      if (!bap_text_->status()) {
        status_ = bap_text_->status();
        return false;
      }
    }
  }
  if (!fap_ready_ && !bap_ready_) return false;
  const bool take_fap =
      fap_ready_ && (!bap_ready_ || fap_next_.frame_number <= bap_next_.frame_number);
  const bool take_bap =
      bap_ready_ && (!fap_ready_ || bap_next_.frame_number <= fap_next_.frame_number);
  out->is_intra = false;
  out->has_fap = take_fap;
  out->has_bap = take_bap;
  out->frame_number = take_fap ? fap_next_.frame_number : bap_next_.frame_number;
  out->time_ms = out->frame_number * 1000.0 / frame_rate_;
  if (take_fap) {
    out->fap = fap_next_;
    fap_ready_ = false;
  }
  if (take_bap) {
    out->bap = bap_next_;
    bap_ready_ = false;
  }
  return true;
}

std::vector<std::string> FapSource::warnings() const {
  std::vector<std::string> w;
  if (fap_text_) w.insert(w.end(), fap_text_->warnings().begin(), fap_text_->warnings().end());
  if (bap_text_) w.insert(w.end(), bap_text_->warnings().begin(), bap_text_->warnings().end());
  return w;
}

const BapTextLayout* FapSource::bap_text_layout() const {
  return bap_text_ ? &bap_text_->layout() : nullptr;
}

}  // namespace fba::codec
