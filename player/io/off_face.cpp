// OFF reader. Based on: the Geomview OFF format ("OFF", "nv nf ne", nv lines
// "x y z", nf lines "n i0 .. i(n-1)"; '#' comments).
#include "player/io/off_face.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fba::player {
namespace {

constexpr long long kMaxCount = 50'000'000;

// Reads the next non-empty, non-comment line into `ls`.
bool next_line(std::istream& in, int* lineno, std::istringstream* ls) {
  std::string line;
  while (std::getline(in, line)) {
    ++*lineno;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    ls->clear();
    ls->str(line);
    return true;
  }
  return false;
}

}  // namespace

Status read_off_face(const std::string& path, Face* face, std::vector<std::string>* /*warnings*/) {
  std::ifstream in(path);
  if (!in) return Status::error(Errc::kIoError, path + ": cannot open");
  int lineno = 0;
  auto fail = [&](Errc code, const std::string& what) {
    return Status::error(code, path + ":" + std::to_string(lineno) + ": " + what);
  };
  std::istringstream ls;
  if (!next_line(in, &lineno, &ls)) return fail(Errc::kSyntax, "empty file, expected 'OFF'");
  std::string magic;
  ls >> magic;
  if (magic != "OFF") return fail(Errc::kSyntax, "expected 'OFF', got '" + magic + "'");
  long long nv = -1, nf = -1;
  if (!(ls >> nv)) {  // counts may be on the next line
    if (!next_line(in, &lineno, &ls)) return fail(Errc::kTruncated, "missing vertex/face counts");
    ls >> nv;
  }
  ls >> nf;
  if (ls.fail() || nv < 0 || nf < 0 || nv > kMaxCount || nf > kMaxCount)
    return fail(Errc::kSyntax, "bad vertex/face counts");
  Mesh mesh;
  mesh.name = std::filesystem::path(path).stem().string();
  // The header's count is untrusted: reserve a bounded amount and let a real
  // mesh grow (a forged count of 50 million reserved 600 MB per file).
  mesh.positions.reserve(static_cast<size_t>(std::min<long long>(nv, 4096)));
  for (long long i = 0; i < nv; ++i) {
    if (!next_line(in, &lineno, &ls))
      return fail(Errc::kTruncated, "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    double x, y, z;
    if (!(ls >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      return fail(Errc::kSyntax, "bad vertex " + std::to_string(i));
    mesh.positions.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  }
  std::vector<std::uint32_t> ids;
  for (long long f = 0; f < nf; ++f) {
    if (!next_line(in, &lineno, &ls))
      return fail(Errc::kTruncated, "file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    long long n = 0;
    if (!(ls >> n) || n < 3 || n > 100000) return fail(Errc::kSyntax, "face " + std::to_string(f) + ": bad vertex count");
    ids.clear();
    for (long long k = 0; k < n; ++k) {
      long long v = -1;
      if (!(ls >> v)) return fail(Errc::kSyntax, "face " + std::to_string(f) + ": expected " + std::to_string(n) + " indices");
      if (v < 0 || v >= nv)
        return fail(Errc::kSyntax, "face " + std::to_string(f) + ": vertex " + std::to_string(v) + " out of range (" +
                                       std::to_string(nv) + " vertices)");
      ids.push_back(static_cast<std::uint32_t>(v));
    }
    for (size_t k = 1; k + 1 < ids.size(); ++k) mesh.triangles.emplace_back(ids[0], ids[k], ids[k + 1]);
  }
  if (mesh.triangles.empty()) return Status::error(Errc::kInvalidMesh, path + ": no faces");
  Face result;
  result.name = mesh.name;
  result.meshes.push_back(std::move(mesh));
  *face = std::move(result);
  return Status::success();
}

}  // namespace fba::player
