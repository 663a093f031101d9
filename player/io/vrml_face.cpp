// VRML 2.0 reader. Based on: ISO/IEC 14772-1 (VRML97) node syntax and the
// Transform composition T * C * R * SR * S * -SR * -C; a recursive-descent
// parser over a token stream of our own (see the header for the subset).
#include "player/io/vrml_face.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include "player/io/image_file.h"
#include "player/io/mesh_builder.h"
#include "player/io/text_file.h"

namespace fba::player {
namespace {

constexpr size_t kMaxBytes = 256u << 20;
constexpr int kMaxDepth = 100;

struct Token {
  enum Kind { kWord, kString, kOpenBrace, kCloseBrace, kOpenBracket, kCloseBracket, kEnd } kind = kEnd;
  std::string text;
  int line = 0;
};

class Lexer {
 public:
  explicit Lexer(const std::string& text) : s_(text) {}
  Token next() {
    skip();
    Token t;
    t.line = line_;
    if (p_ >= s_.size()) return t;
    const char c = s_[p_];
    if (c == '{' || c == '}' || c == '[' || c == ']') {
      ++p_;
      t.kind = c == '{' ? Token::kOpenBrace : c == '}' ? Token::kCloseBrace : c == '[' ? Token::kOpenBracket : Token::kCloseBracket;
      return t;
    }
    if (c == '"') {
      ++p_;
      t.kind = Token::kString;
      while (p_ < s_.size() && s_[p_] != '"') {
        if (s_[p_] == '\\' && p_ + 1 < s_.size()) ++p_;
        if (s_[p_] == '\n') ++line_;
        t.text.push_back(s_[p_++]);
      }
      if (p_ < s_.size()) ++p_;
      else t.kind = Token::kEnd;  // unterminated string: treated as end (parser reports)
      return t;
    }
    t.kind = Token::kWord;
    while (p_ < s_.size()) {
      const char d = s_[p_];
      if (d == ' ' || d == '\t' || d == '\n' || d == '\r' || d == ',' || d == '#' || d == '{' || d == '}' || d == '[' ||
          d == ']' || d == '"')
        break;
      t.text.push_back(d);
      ++p_;
    }
    return t;
  }
  int line() const { return line_; }

 private:
  void skip() {
    while (p_ < s_.size()) {
      const char c = s_[p_];
      if (c == '\n') {
        ++line_;
        ++p_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == ',') {
        ++p_;
      } else if (c == '#') {
        while (p_ < s_.size() && s_[p_] != '\n') ++p_;
      } else {
        break;
      }
    }
  }
  const std::string& s_;
  size_t p_ = 0;
  int line_ = 1;
};

struct ParsedShape {
  std::string name;
  glm::dmat4 world{1.0};
  std::vector<glm::vec3> points;
  std::vector<glm::vec2> uvs;
  std::vector<long> coord_index, tex_index;
  bool ccw = true;
  glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f};
  std::string texture_url;
  int line = 0;
};

// Geometry/appearance data collected while parsing one Shape.
struct ShapeData {
  std::vector<glm::vec3> points;
  std::vector<glm::vec2> uvs;
  std::vector<long> coord_index, tex_index;
  bool ccw = true;
  std::string ifs_name;
  glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f};
  std::string texture_url;
};

class Parser {
 public:
  Parser(const std::string& text, const std::string& path, std::vector<std::string>* warnings)
      : lex_(text), path_(path), warnings_(warnings) {
    advance();
  }

  Status parse(std::vector<ParsedShape>* shapes) {
    shapes_ = shapes;
    while (tok_.kind != Token::kEnd) {
      if (Status st = statement(glm::dmat4(1.0), "", 0); !st) return st;
    }
    return status_;
  }

 private:
  void advance() { tok_ = lex_.next(); }
  Status fail(const std::string& what) const {
    return Status::error(Errc::kSyntax, path_ + ":" + std::to_string(tok_.line) + ": " + what);
  }
  bool is_word(const char* w) const { return tok_.kind == Token::kWord && tok_.text == w; }
  void warn_once(const std::string& type) {
    if (warned_.insert(type).second && warnings_) warnings_->push_back(path_ + ": skipped VRML node type " + type);
  }

  Status expect(Token::Kind k, const char* what) {
    if (tok_.kind != k) return fail(std::string("expected ") + what + (tok_.kind == Token::kEnd ? " before end of file" : ", got '" + tok_.text + "'"));
    advance();
    return Status::success();
  }

  Status number(double* out) {
    if (tok_.kind != Token::kWord) return fail("expected a number");
    char* end = nullptr;
    const double v = std::strtod(tok_.text.c_str(), &end);
    if (*end != '\0' || !std::isfinite(v)) return fail("'" + tok_.text + "' is not a number");
    *out = v;
    advance();
    return Status::success();
  }
  bool at_number() const {
    if (tok_.kind != Token::kWord || tok_.text.empty()) return false;
    const char c = tok_.text[0];
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
  }
  Status numbers(std::vector<double>* out, size_t limit) {  // [ n n n ... ] or a single group of numbers
    if (tok_.kind == Token::kOpenBracket) {
      advance();
      while (tok_.kind != Token::kCloseBracket) {
        if (tok_.kind == Token::kEnd) return fail("unterminated '['");
        double v;
        if (Status st = number(&v); !st) return st;
        if (out->size() >= limit) return fail("list too long");
        out->push_back(v);
      }
      advance();
      return Status::success();
    }
    while (at_number()) {
      double v;
      if (Status st = number(&v); !st) return st;
      out->push_back(v);
    }
    return Status::success();
  }
  Status fixed(int n, double* out) {
    for (int i = 0; i < n; ++i)
      if (Status st = number(&out[i]); !st) return st;
    return Status::success();
  }
  Status boolean(bool* out) {
    if (is_word("TRUE")) *out = true;
    else if (is_word("FALSE")) *out = false;
    else return fail("expected TRUE or FALSE");
    advance();
    return Status::success();
  }

  // Skips a field value of unknown type.
  Status skip_value(int depth) {
    if (depth > kMaxDepth) return fail("nesting too deep");
    if (tok_.kind == Token::kOpenBracket || tok_.kind == Token::kOpenBrace) return skip_balanced(depth);
    if (tok_.kind == Token::kString) {
      advance();
      return Status::success();
    }
    if (tok_.kind != Token::kWord) return fail("expected a field value");
    if (at_number() || is_word("TRUE") || is_word("FALSE")) {
      while (at_number() || is_word("TRUE") || is_word("FALSE")) advance();
      return Status::success();
    }
    if (is_word("NULL")) {
      advance();
      return Status::success();
    }
    if (is_word("USE")) {
      advance();
      advance();
      return Status::success();
    }
    if (is_word("DEF")) {
      advance();
      advance();
    }
    advance();  // node type name
    if (tok_.kind != Token::kOpenBrace) return fail("expected '{' after a node type");
    return skip_balanced(depth);
  }
  Status skip_balanced(int depth) {
    int level = 0;
    do {
      if (tok_.kind == Token::kOpenBrace || tok_.kind == Token::kOpenBracket) ++level;
      else if (tok_.kind == Token::kCloseBrace || tok_.kind == Token::kCloseBracket) --level;
      else if (tok_.kind == Token::kEnd) return fail("unbalanced brackets: file ends inside a node");
      if (level > kMaxDepth + depth) return fail("nesting too deep");
      advance();
    } while (level > 0);
    return Status::success();
  }

  // A top-level statement or a children entry: [DEF name] Type { ... } | USE name | ROUTE/PROTO.
  Status statement(const glm::dmat4& parent, const std::string& parent_name, int depth) {
    if (depth > kMaxDepth) return fail("nesting too deep");
    if (is_word("ROUTE")) {
      for (int i = 0; i < 4; ++i) advance();
      return Status::success();
    }
    if (is_word("PROTO") || is_word("EXTERNPROTO")) {
      warn_once(tok_.text);
      advance();
      advance();
      if (tok_.kind == Token::kOpenBracket) {
        if (Status st = skip_balanced(depth); !st) return st;
      }
      if (tok_.kind == Token::kOpenBrace) return skip_balanced(depth);
      if (tok_.kind == Token::kString || tok_.kind == Token::kOpenBracket) return skip_value(depth);
      return Status::success();
    }
    std::string def;
    if (is_word("USE")) {
      advance();
      const std::string name = tok_.text;
      advance();
      auto it = defs_.find(name);
      if (it == defs_.end()) return fail("USE of undefined name '" + name + "'");
      // Re-instantiate a DEF'd Transform/Shape under this parent: replay its shapes.
      for (const auto& [shape_index, local] : it->second) {
        ParsedShape copy = (*shapes_)[shape_index];
        copy.world = parent * local;
        copy.name += "_use";
        shapes_->push_back(std::move(copy));
      }
      return Status::success();
    }
    if (is_word("DEF")) {
      advance();
      def = tok_.text;
      advance();
    }
    if (tok_.kind != Token::kWord) return fail("expected a node");
    const std::string type = tok_.text;
    advance();
    const size_t first_shape = shapes_->size();
    Status st;
    if (type == "Transform") {
      st = transform(parent, def.empty() ? parent_name : def, depth);
    } else if (type == "Group" || type == "Anchor" || type == "Collision" || type == "Billboard") {
      st = group(parent, def.empty() ? parent_name : def, depth);
    } else if (type == "Shape") {
      st = shape(parent, parent_name, depth);
    } else {
      warn_once(type);
      if (tok_.kind != Token::kOpenBrace) return fail("expected '{' after " + type);
      st = skip_balanced(depth);
    }
    if (!st) return st;
    if (!def.empty()) {
      auto& list = defs_[def];
      list.clear();
      const glm::dmat4 inv = glm::inverse(parent);
      for (size_t i = first_shape; i < shapes_->size(); ++i) list.emplace_back(i, inv * (*shapes_)[i].world);
    }
    return Status::success();
  }

  Status children(const glm::dmat4& world, const std::string& name, int depth) {
    if (tok_.kind == Token::kOpenBracket) {
      advance();
      while (tok_.kind != Token::kCloseBracket) {
        if (tok_.kind == Token::kEnd) return fail("unterminated children list");
        if (Status st = statement(world, name, depth + 1); !st) return st;
      }
      advance();
      return Status::success();
    }
    return statement(world, name, depth + 1);
  }

  Status group(const glm::dmat4& parent, const std::string& name, int depth) {
    if (Status st = expect(Token::kOpenBrace, "'{'"); !st) return st;
    while (tok_.kind != Token::kCloseBrace) {
      if (tok_.kind == Token::kEnd) return fail("unterminated node");
      const std::string field = tok_.text;
      advance();
      if (field == "children" || field == "choice" || field == "level") {
        if (Status st = children(parent, name, depth); !st) return st;
      } else if (Status st = skip_value(depth); !st) {
        return st;
      }
    }
    advance();
    return Status::success();
  }

  Status transform(const glm::dmat4& parent, const std::string& name, int depth) {
    if (Status st = expect(Token::kOpenBrace, "'{'"); !st) return st;
    double t[3] = {0, 0, 0}, r[4] = {0, 0, 1, 0}, s[3] = {1, 1, 1}, c[3] = {0, 0, 0}, so[4] = {0, 0, 1, 0};
    // Children must see the final matrix, but fields may come after children:
    // parse children into a temporary list and fix their matrices afterwards.
    const size_t first_shape = shapes_->size();
    bool had_children = false;
    while (tok_.kind != Token::kCloseBrace) {
      if (tok_.kind == Token::kEnd) return fail("unterminated Transform");
      const std::string field = tok_.text;
      advance();
      Status st;
      if (field == "translation") st = fixed(3, t);
      else if (field == "rotation") st = fixed(4, r);
      else if (field == "scale") st = fixed(3, s);
      else if (field == "center") st = fixed(3, c);
      else if (field == "scaleOrientation") st = fixed(4, so);
      else if (field == "children") {
        had_children = true;
        st = children(glm::dmat4(1.0), name, depth);
      } else st = skip_value(depth);
      if (!st) return st;
    }
    advance();
    auto rot = [](const double* a) {
      const glm::dvec3 axis(a[0], a[1], a[2]);
      const double len = glm::length(axis);
      if (len == 0 || a[3] == 0) return glm::dmat4(1.0);
      return glm::rotate(glm::dmat4(1.0), a[3], axis / len);
    };
    const glm::dvec3 C(c[0], c[1], c[2]);
    const glm::dmat4 local = glm::translate(glm::dmat4(1.0), glm::dvec3(t[0], t[1], t[2])) *
                             glm::translate(glm::dmat4(1.0), C) * rot(r) * rot(so) *
                             glm::scale(glm::dmat4(1.0), glm::dvec3(s[0], s[1], s[2])) * glm::inverse(rot(so)) *
                             glm::translate(glm::dmat4(1.0), -C);
    if (had_children)
      for (size_t i = first_shape; i < shapes_->size(); ++i) (*shapes_)[i].world = parent * local * (*shapes_)[i].world;
    return Status::success();
  }

  Status shape(const glm::dmat4& parent, const std::string& parent_name, int depth) {
    const int line = tok_.line;
    if (Status st = expect(Token::kOpenBrace, "'{'"); !st) return st;
    ShapeData d;
    while (tok_.kind != Token::kCloseBrace) {
      if (tok_.kind == Token::kEnd) return fail("unterminated Shape");
      const std::string field = tok_.text;
      advance();
      Status st;
      if (field == "appearance") st = node_value(&d, depth, "Appearance");
      else if (field == "geometry") st = node_value(&d, depth, "geometry");
      else st = skip_value(depth);
      if (!st) return st;
    }
    advance();
    if (d.coord_index.empty()) return Status::success();  // e.g. IndexedLineSet: skipped
    ParsedShape p;
    std::string n = d.ifs_name;
    const std::string suffix = "-FACES";
    if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      n.resize(n.size() - suffix.size());
    if (n.empty()) n = parent_name;
    if (n.empty()) n = "shape" + std::to_string(shapes_->size());
    for (const ParsedShape& other : *shapes_)
      if (other.name == n) n += "_" + std::to_string(shapes_->size());
    p.name = n;
    p.world = parent;
    p.points = std::move(d.points);
    p.uvs = std::move(d.uvs);
    p.coord_index = std::move(d.coord_index);
    p.tex_index = std::move(d.tex_index);
    p.ccw = d.ccw;
    p.color = d.color;
    p.texture_url = d.texture_url;
    p.line = line;
    shapes_->push_back(std::move(p));
    return Status::success();
  }

  // Parses a node-valued field inside a Shape (Appearance, Material,
  // ImageTexture, IndexedFaceSet, Coordinate, TextureCoordinate).
  Status node_value(ShapeData* d, int depth, const char* context) {
    if (depth > kMaxDepth) return fail("nesting too deep");
    if (is_word("NULL")) {
      advance();
      return Status::success();
    }
    if (is_word("USE")) {
      warn_once(std::string("USE inside ") + context);
      advance();
      advance();
      return Status::success();
    }
    std::string def;
    if (is_word("DEF")) {
      advance();
      def = tok_.text;
      advance();
    }
    const std::string type = tok_.text;
    advance();
    if (tok_.kind != Token::kOpenBrace) return fail("expected '{' after " + type);
    if (type != "Appearance" && type != "Material" && type != "ImageTexture" && type != "IndexedFaceSet" &&
        type != "Coordinate" && type != "TextureCoordinate") {
      warn_once(type);
      return skip_balanced(depth);
    }
    if (type == "IndexedFaceSet") d->ifs_name = def;
    advance();
    while (tok_.kind != Token::kCloseBrace) {
      if (tok_.kind == Token::kEnd) return fail("unterminated " + type);
      const std::string field = tok_.text;
      advance();
      Status st;
      std::vector<double> v;
      if (type == "Appearance" && (field == "material" || field == "texture")) {
        st = node_value(d, depth + 1, "Appearance");
      } else if (type == "Material" && field == "diffuseColor") {
        double c[3];
        st = fixed(3, c);
        if (st) d->color = glm::vec4(c[0], c[1], c[2], d->color.a);
      } else if (type == "Material" && field == "transparency") {
        double a;
        st = number(&a);
        if (st) d->color.a = static_cast<float>(1.0 - a);
      } else if (type == "ImageTexture" && field == "url") {
        if (tok_.kind == Token::kString) {
          d->texture_url = tok_.text;
          advance();
        } else if (tok_.kind == Token::kOpenBracket) {
          advance();
          while (tok_.kind == Token::kString) {
            if (d->texture_url.empty()) d->texture_url = tok_.text;
            advance();
          }
          st = expect(Token::kCloseBracket, "']'");
        } else {
          st = fail("expected a url string");
        }
      } else if (type == "IndexedFaceSet" && (field == "coord" || field == "texCoord")) {
        st = node_value(d, depth + 1, "IndexedFaceSet");
      } else if (type == "IndexedFaceSet" && (field == "coordIndex" || field == "texCoordIndex")) {
        st = numbers(&v, 1u << 26);
        auto& dst = field == "coordIndex" ? d->coord_index : d->tex_index;
        for (double x : v) {
          if (x != std::floor(x) || x < -1 || x > 1e9) {
            st = fail(field + ": '" + std::to_string(x) + "' is not an index");
            break;
          }
          dst.push_back(static_cast<long>(x));
        }
      } else if (type == "IndexedFaceSet" && field == "ccw") {
        st = boolean(&d->ccw);
      } else if (type == "Coordinate" && field == "point") {
        st = numbers(&v, 3u << 24);
        if (st && v.size() % 3) st = fail("Coordinate point count is not a multiple of 3");
        for (size_t i = 0; st && i + 2 < v.size(); i += 3)
          d->points.emplace_back(static_cast<float>(v[i]), static_cast<float>(v[i + 1]), static_cast<float>(v[i + 2]));
      } else if (type == "TextureCoordinate" && field == "point") {
        st = numbers(&v, 2u << 24);
        if (st && v.size() % 2) st = fail("TextureCoordinate point count is not a multiple of 2");
        for (size_t i = 0; st && i + 1 < v.size(); i += 2)
          d->uvs.emplace_back(static_cast<float>(v[i]), static_cast<float>(1.0 - v[i + 1]));  // VRML t runs up
      } else {
        st = skip_value(depth + 1);
      }
      if (!st) return st;
    }
    advance();
    return Status::success();
  }

  Lexer lex_;
  Token tok_;
  std::string path_;
  std::vector<std::string>* warnings_;
  std::vector<ParsedShape>* shapes_ = nullptr;
  std::map<std::string, std::vector<std::pair<size_t, glm::dmat4>>> defs_;
  std::set<std::string> warned_;
  Status status_;
};

}  // namespace

Status read_vrml_face(const std::string& path, Face* face, std::vector<std::string>* warnings) {
  std::string text;
  if (Status st = read_text_file(path, &text); !st) return st;
  if (text.size() > kMaxBytes) return Status::error(Errc::kOutOfRange, path + ": file larger than 256 MiB");
  if (text.rfind("#VRML V2.0", 0) != 0)
    return Status::error(Errc::kSyntax, path + ":1: not a VRML 2.0 file (expected '#VRML V2.0 utf8')");
  std::vector<ParsedShape> shapes;
  Parser parser(text, path, warnings);
  if (Status st = parser.parse(&shapes); !st) return st;

  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  Face result;
  result.name = std::filesystem::path(path).stem().string();
  std::map<std::string, int> texture_of_url;
  for (ParsedShape& sh : shapes) {
    const std::string ctx = path + ":" + std::to_string(sh.line) + ": shape '" + sh.name + "'";
    std::vector<glm::vec3> world_points(sh.points.size());
    for (size_t i = 0; i < sh.points.size(); ++i) world_points[i] = glm::vec3(sh.world * glm::dvec4(glm::dvec3(sh.points[i]), 1.0));
    const bool mirrored = glm::determinant(glm::dmat3(sh.world)) < 0;
    const bool flip = (!sh.ccw) != mirrored;
    const bool has_tex = !sh.uvs.empty();
    const std::vector<long>& tex_index = sh.tex_index.empty() ? sh.coord_index : sh.tex_index;
    if (has_tex && tex_index.size() != sh.coord_index.size())
      return Status::error(Errc::kSyntax, ctx + ": texCoordIndex has " + std::to_string(tex_index.size()) +
                                              " entries, coordIndex " + std::to_string(sh.coord_index.size()));
    MeshBuilder builder(world_points, 0, world_points.size(), has_tex ? &sh.uvs : nullptr);
    std::vector<std::uint32_t> ids;
    for (size_t i = 0; i <= sh.coord_index.size(); ++i) {
      const bool end_poly = i == sh.coord_index.size() || sh.coord_index[i] < 0;
      if (end_poly) {
        if (ids.size() >= 3) {
          if (flip) std::reverse(ids.begin() + 1, ids.end());
          builder.polygon(ids);
        }
        ids.clear();
        continue;
      }
      const long ci = sh.coord_index[i];
      if (ci >= static_cast<long>(world_points.size()))
        return Status::error(Errc::kSyntax, ctx + ": coordIndex " + std::to_string(ci) + " out of range (" +
                                                std::to_string(world_points.size()) + " points)");
      long ti = -1;
      if (has_tex) {
        ti = tex_index[i];
        if (ti < 0 || ti >= static_cast<long>(sh.uvs.size()))
          return Status::error(Errc::kSyntax, ctx + ": texCoordIndex " + std::to_string(ti) + " out of range");
      }
      ids.push_back(builder.vertex(static_cast<size_t>(ci), ti));
    }
    if (builder.triangle_count() == 0) continue;
    Mesh mesh = builder.finish();
    mesh.name = sh.name;
    mesh.base_color = sh.color;
    mesh.role = MeshRole::kOther;
    if (!sh.texture_url.empty()) {
      auto known = texture_of_url.find(sh.texture_url);
      if (known != texture_of_url.end()) {
        mesh.texture = known->second;
      } else {
        Image img;
        const std::string tex_path = (dir / sh.texture_url).string();
        if (Status st = read_image_file(tex_path, &img); st) {
          mesh.texture = static_cast<int>(result.textures.size());
          texture_of_url[sh.texture_url] = mesh.texture;
          result.textures.push_back(std::move(img));
        } else if (warnings) {
          warnings->push_back(st.message + " (texture of '" + sh.name + "' skipped)");
        }
      }
    }
    result.meshes.push_back(std::move(mesh));
  }
  if (result.meshes.empty()) return Status::error(Errc::kInvalidMesh, path + ": no IndexedFaceSet with faces");
  *face = std::move(result);
  return Status::success();
}

}  // namespace fba::player
