// Xface .fdp XML import with a minimal XML tokenizer of our own (see header).
#include "player/io/xface_fdp.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <vector>

#include "player/io/text_file.h"

namespace fba::player {
namespace {

constexpr size_t kMaxBytes = 16u << 20;
constexpr int kMaxDepth = 64;

struct Tag {
  std::string name;
  std::map<std::string, std::string> attrs;
  bool closing = false;       // </name>
  bool self_closing = false;  // <name/>
  int line = 1;
};

class XmlTokenizer {
 public:
  XmlTokenizer(std::string_view text, const std::string& src) : text_(text), src_(src) {}

  // Next tag; false at end of input (status_ ok) or on error (status_ set).
  bool next(Tag* tag) {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c != '<') {
        advance();
        continue;  // character data is not used by this importer
      }
      if (starts_with("<!--")) {
        if (!skip_past("-->")) return fail("unterminated comment");
        continue;
      }
      if (starts_with("<?")) {
        if (!skip_past("?>")) return fail("unterminated <? declaration");
        continue;
      }
      if (starts_with("<![CDATA[")) {
        if (!skip_past("]]>")) return fail("unterminated CDATA section");
        continue;
      }
      if (starts_with("<!")) {
        if (!skip_past(">")) return fail("unterminated <! declaration");
        continue;
      }
      return read_tag(tag);
    }
    return false;
  }

  const Status& status() const { return status_; }
  int line() const { return line_; }

 private:
  void advance() {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
  bool starts_with(std::string_view s) const { return text_.substr(pos_, s.size()) == s; }
  bool skip_past(std::string_view end) {
    while (pos_ < text_.size()) {
      if (starts_with(end)) {
        pos_ += end.size();
        return true;
      }
      advance();
    }
    return false;
  }
  bool fail(const std::string& what) {
    status_ = Status::error(Errc::kSyntax, src_ + ":" + std::to_string(line_) + ": " + what);
    return false;
  }
  static bool name_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ':';
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) advance();
  }
  bool read_name(std::string* out) {
    const size_t start = pos_;
    while (pos_ < text_.size() && name_char(text_[pos_])) ++pos_;
    if (pos_ == start) return false;
    *out = std::string(text_.substr(start, pos_ - start));
    return true;
  }
  bool decode(std::string_view raw, std::string* out) {
    out->clear();
    for (size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '&') {
        out->push_back(raw[i]);
        continue;
      }
      const size_t semi = raw.find(';', i);
      if (semi == std::string_view::npos || semi - i > 10) return fail("bad entity reference");
      const std::string_view ent = raw.substr(i + 1, semi - i - 1);
      if (ent == "lt") out->push_back('<');
      else if (ent == "gt") out->push_back('>');
      else if (ent == "amp") out->push_back('&');
      else if (ent == "quot") out->push_back('"');
      else if (ent == "apos") out->push_back('\'');
      else if (ent.size() > 1 && ent[0] == '#') {
        const bool hex = ent[1] == 'x';
        const std::string digits(ent.substr(hex ? 2 : 1));
        char* end = nullptr;
        const long code = std::strtol(digits.c_str(), &end, hex ? 16 : 10);
        if (digits.empty() || *end != '\0' || code <= 0 || code > 127) return fail("unsupported character reference");
        out->push_back(static_cast<char>(code));
      } else {
        return fail("unknown entity '&" + std::string(ent) + ";'");
      }
      i = semi;
    }
    return true;
  }
  bool read_tag(Tag* tag) {
    *tag = Tag{};
    tag->line = line_;
    ++pos_;  // '<'
    if (pos_ < text_.size() && text_[pos_] == '/') {
      tag->closing = true;
      ++pos_;
    }
    if (!read_name(&tag->name)) return fail("expected a tag name after '<'");
    while (true) {
      skip_space();
      if (pos_ >= text_.size()) return fail("unterminated tag <" + tag->name + ">");
      const char c = text_[pos_];
      if (c == '>') {
        ++pos_;
        return true;
      }
      if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '>' && !tag->closing) {
        pos_ += 2;
        tag->self_closing = true;
        return true;
      }
      if (tag->closing) return fail("unexpected content in </" + tag->name + ">");
      std::string key;
      if (!read_name(&key)) return fail("bad attribute in <" + tag->name + ">");
      skip_space();
      if (pos_ >= text_.size() || text_[pos_] != '=') return fail("expected '=' after attribute '" + key + "'");
      ++pos_;
      skip_space();
      if (pos_ >= text_.size() || (text_[pos_] != '"' && text_[pos_] != '\''))
        return fail("attribute '" + key + "' needs a quoted value");
      const char quote = text_[pos_++];
      const size_t start = pos_;
      while (pos_ < text_.size() && text_[pos_] != quote) {
        if (text_[pos_] == '<') return fail("'<' in attribute '" + key + "'");
        advance();
      }
      if (pos_ >= text_.size()) return fail("unterminated value of attribute '" + key + "'");
      std::string value;
      if (!decode(text_.substr(start, pos_ - start), &value)) return false;
      ++pos_;
      if (tag->attrs.count(key)) return fail("duplicate attribute '" + key + "'");
      tag->attrs.emplace(std::move(key), std::move(value));
    }
  }

  std::string_view text_;
  const std::string& src_;
  size_t pos_ = 0;
  int line_ = 1;
  Status status_;
};

bool parse_double(const std::string& s, double* out) {
  if (s.empty() || s.size() > 64) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
  if (!end || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace

Status parse_xface_fdp(std::string_view text, const std::string& src, FdpSidecar* out) {
  if (text.size() > kMaxBytes) return Status::error(Errc::kOutOfRange, src + ": file larger than 16 MiB");
  XmlTokenizer tok(text, src);
  FdpSidecar s;
  std::vector<std::string> stack;
  bool seen_root = false;
  Tag tag;
  auto err = [&](Errc code, int line, const std::string& what) {
    return Status::error(code, src + ":" + std::to_string(line) + ": " + what);
  };
  while (tok.next(&tag)) {
    if (tag.closing) {
      if (stack.empty() || stack.back() != tag.name)
        return err(Errc::kSyntax, tag.line, "unexpected </" + tag.name + ">" +
                                                (stack.empty() ? "" : " (open: <" + stack.back() + ">)"));
      stack.pop_back();
      continue;
    }
    if (stack.empty()) {
      if (seen_root) return err(Errc::kSyntax, tag.line, "content after the root element");
      if (tag.name != "xfdp") return err(Errc::kSyntax, tag.line, "root element is <" + tag.name + ">, not <xfdp>");
      seen_root = true;
    }
    if (tag.name == "fapu") {
      Fapu f;
      struct Field {
        const char* name;
        double* dst;
      };
      const Field fields[] = {{"ES0", &f.es0}, {"IRISD0", &f.irisd0}, {"ENS0", &f.ens0}, {"MNS0", &f.mns0}, {"MW0", &f.mw0}};
      for (const Field& fd : fields) {
        auto it = tag.attrs.find(fd.name);
        if (it == tag.attrs.end()) return err(Errc::kSyntax, tag.line, std::string("<fapu> lacks ") + fd.name);
        if (!parse_double(it->second, fd.dst))
          return err(Errc::kSyntax, tag.line, std::string("<fapu> ") + fd.name + " = '" + it->second + "' is not a number");
        if (*fd.dst <= 0) return err(Errc::kOutOfRange, tag.line, std::string("<fapu> ") + fd.name + " is not positive");
      }
      s.stated_fapu = f;
    } else if (tag.name == "fdp") {
      auto name = tag.attrs.find("name");
      auto index = tag.attrs.find("index");
      auto affects = tag.attrs.find("affects");
      if (name == tag.attrs.end() || index == tag.attrs.end())
        return err(Errc::kSyntax, tag.line, "<fdp> needs 'name' and 'index'");
      const auto id = parse_fp_id(name->second);
      if (!id) return err(Errc::kSyntax, tag.line, "<fdp name=\"" + name->second + "\"> is not an MPEG-4 feature point");
      const std::string& is = index->second;
      if (is.empty() || is.size() > 9 || is.find_first_not_of("0123456789") != std::string::npos)
        return err(Errc::kOutOfRange, tag.line, name->second + ": index '" + is + "' is not a vertex index");
      FdpBinding b;
      b.id = *id;
      b.vertex = std::stoll(is);
      if (affects != tag.attrs.end()) {
        // 3ds Max VRML exports name the IndexedFaceSet "<object>-FACES"; the
        // VRML reader names the mesh "<object>" (player/io/vrml_face.h).
        b.mesh = affects->second;
        const std::string suffix = "-FACES";
        if (b.mesh.size() > suffix.size() && b.mesh.compare(b.mesh.size() - suffix.size(), suffix.size(), suffix) == 0)
          b.mesh.resize(b.mesh.size() - suffix.size());
      }
      s.points.push_back(std::move(b));
    }
    if (!tag.self_closing) {
      if (stack.size() >= kMaxDepth) return err(Errc::kSyntax, tag.line, "elements nested too deeply");
      stack.push_back(tag.name);
    }
  }
  if (!tok.status().ok()) return tok.status();
  if (!seen_root) return Status::error(Errc::kSyntax, src + ": no <xfdp> element");
  if (!stack.empty())
    return Status::error(Errc::kTruncated, src + ":" + std::to_string(tok.line()) + ": <" + stack.back() + "> is not closed");
  *out = std::move(s);
  return Status::success();
}

Status read_xface_fdp(const std::string& path, FdpSidecar* out) {
  std::string text;
  if (Status st = read_text_file(path, &text); !st) return st;
  return parse_xface_fdp(text, path, out);
}

}  // namespace fba::player
