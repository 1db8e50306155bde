// Mesh loading: OBJ, STL (ascii and binary) and OFF parsers sharing one clean-up step.
// Files are read whole and parsed in place with std::from_chars (no iostream per token).
#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_io.h>
#include <graspsim/planner/mesh_properties.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <vector>

namespace gs {

namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- messages

// text safe to quote in a message: non-printable bytes as \xNN, long text shortened
std::string printable(std::string_view s, std::size_t max_len = 60) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < max_len; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 32 && c < 127) {
      out.push_back(static_cast<char>(c));
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (s.size() > max_len) out += "...";
  return out;
}

std::string in_quotes(std::string_view s) { return "'" + printable(s) + "'"; }

std::string number(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// an extent for a size warning: one decimal from 1 to 1e4, three significant digits otherwise
std::string extent_text(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, x >= 1.0 && x < 1e4 ? "%.1f" : "%.3g", x);
  return buf;
}

struct Context {
  std::string path;
  double scale = 1.0;

  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError("mesh '" + path + "': " + problem);
  }
  [[noreturn]] void fail_at(int line, const std::string& problem) const {
    throw InputError("mesh '" + path + "' line " + std::to_string(line) + ": " + problem);
  }
  std::string warning(const std::string& text) const { return "mesh '" + path + "': " + text; }
};

// ---------------------------------------------------------------- text scanning

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// splits a buffer into lines ('\n', with a trailing '\r' removed), counting from 1
class LineReader {
 public:
  explicit LineReader(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}

  bool next(std::string_view& line) {
    if (p_ >= end_) return false;
    const void* nl = std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
    const char* e = nl ? static_cast<const char*>(nl) : end_;
    line = std::string_view(p_, static_cast<std::size_t>(e - p_));
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    p_ = nl ? e + 1 : end_;
    ++line_number_;
    return true;
  }
  int line_number() const { return line_number_; }

 private:
  const char* p_;
  const char* end_;
  int line_number_ = 0;
};

// removes a '#' comment and surrounding blanks
std::string_view strip_comment(std::string_view line) {
  if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  while (!line.empty() && is_space(line.front())) line.remove_prefix(1);
  while (!line.empty() && is_space(line.back())) line.remove_suffix(1);
  return line;
}

// next blank-separated token of rest (empty at the end)
std::string_view next_token(std::string_view& rest) {
  std::size_t i = 0;
  while (i < rest.size() && is_space(rest[i])) ++i;
  std::size_t j = i;
  while (j < rest.size() && !is_space(rest[j])) ++j;
  const std::string_view tok = rest.substr(i, j - i);
  rest.remove_prefix(j);
  return tok;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto ca = static_cast<unsigned char>(a[i]), cb = static_cast<unsigned char>(b[i]);
    if (std::tolower(ca) != std::tolower(cb)) return false;
  }
  return true;
}

// a whole token as a double; NaN and inf parse (the caller rejects them). Overflow gives inf,
// underflow the denormal or zero strtod returns.
bool parse_double(std::string_view tok, double& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const char* end = tok.data() + tok.size();
  const auto [ptr, ec] = std::from_chars(tok.data(), end, out);
  if (ptr != end) return false;
  if (ec == std::errc::result_out_of_range) {
    const std::string copy(tok);
    out = std::strtod(copy.c_str(), nullptr);
    return true;
  }
  return ec == std::errc();
}

// a whole token as an integer (false on junk or overflow of long long)
bool parse_integer(std::string_view tok, long long& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const char* end = tok.data() + tok.size();
  const auto [ptr, ec] = std::from_chars(tok.data(), end, out);
  return ptr == end && ec == std::errc();
}

// ---------------------------------------------------------------- raw geometry

// parsed geometry before clean-up; tri_line[k] is the source line of triangle k (0 if none)
struct RawMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> tri_line;
};

// scales and checks one parsed vertex; describe() names it in a message ("vertex 5") and is
// called only on failure
template <class Describe>
Eigen::Vector3d checked_vertex(const Context& ctx, int line, const Describe& describe,
                               const double xyz[3], const std::string_view toks[3]) {
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(xyz[k])) {
      ctx.fail_at(line, describe() + " has non-finite coordinate " + in_quotes(toks[k]));
    }
    v[k] = xyz[k] * ctx.scale;
    if (!std::isfinite(v[k])) {
      ctx.fail_at(line, describe() + " coordinate " + in_quotes(toks[k]) +
                            " is not finite after scale " + number(ctx.scale));
    }
  }
  return v;
}

// reads up to 3 coordinates from rest; returns how many number tokens were read before the
// end of the line (so the caller can report "got 2"); a non-number among them is an error
int read_coordinates(const Context& ctx, int line, std::string_view full_line, const char* what,
                     std::string_view& rest, double xyz[3], std::string_view toks[3]) {
  for (int k = 0; k < 3; ++k) {
    toks[k] = next_token(rest);
    if (toks[k].empty()) return k;
    if (!parse_double(toks[k], xyz[k])) {
      ctx.fail_at(line, std::string("cannot parse ") + what + " coordinate " + in_quotes(toks[k]) +
                            " in " + in_quotes(full_line));
    }
  }
  return 3;
}

// ---------------------------------------------------------------- OBJ

// the vertex part of an OBJ face token (i, i/j, i//k, i/j/k); false if malformed
bool obj_vertex_index(std::string_view tok, long long& index) {
  const std::size_t slash = tok.find('/');
  if (!parse_integer(tok.substr(0, slash), index)) return false;
  if (slash == std::string_view::npos) return true;
  // texture and normal parts: at most two more fields, each empty or an integer
  std::string_view rest = tok.substr(slash + 1);
  for (int field = 0; field < 2; ++field) {
    const std::size_t s = rest.find('/');
    const std::string_view part = rest.substr(0, s);
    long long ignored = 0;
    if (!part.empty() && !parse_integer(part, ignored)) return false;
    if (s == std::string_view::npos) return true;
    rest = rest.substr(s + 1);
  }
  return false;  // a third slash
}

RawMesh parse_obj(const Context& ctx, std::string_view text, std::vector<std::string>& warnings) {
  RawMesh raw;
  raw.vertices.reserve(text.size() / 40);
  raw.triangles.reserve(text.size() / 40);
  raw.tri_line.reserve(text.size() / 40);
  LineReader reader(text);
  std::string_view full;
  std::vector<int> polygon;
  int unknown_lines = 0, first_unknown_line = 0;
  std::string first_unknown;
  while (reader.next(full)) {
    const int line = reader.line_number();
    std::string_view rest = strip_comment(full);
    if (rest.empty()) continue;
    const std::string_view kw = next_token(rest);
    if (kw == "v") {
      double xyz[3];
      std::string_view toks[3];
      const int got = read_coordinates(ctx, line, full, "vertex", rest, xyz, toks);
      if (got < 3) {
        ctx.fail_at(line, "vertex needs 3 coordinates, got " + std::to_string(got) + " in " +
                              in_quotes(full));
      }
      // optional w and extra values (vertex colours): numbers, at most 4 more
      int extra = 0;
      for (std::string_view tok = next_token(rest); !tok.empty(); tok = next_token(rest)) {
        double ignored = 0.0;
        if (!parse_double(tok, ignored)) {
          ctx.fail_at(line,
                      "cannot parse vertex value " + in_quotes(tok) + " in " + in_quotes(full));
        }
        if (++extra > 4) ctx.fail_at(line, "too many values for a vertex in " + in_quotes(full));
      }
      const auto what = [&] { return "vertex " + std::to_string(raw.vertices.size() + 1); };
      raw.vertices.push_back(checked_vertex(ctx, line, what, xyz, toks));
    } else if (kw == "f") {
      polygon.clear();
      for (std::string_view tok = next_token(rest); !tok.empty(); tok = next_token(rest)) {
        long long index = 0;
        if (!obj_vertex_index(tok, index)) {
          ctx.fail_at(line, "cannot parse face index " + in_quotes(tok) + " in " + in_quotes(full));
        }
        const auto defined = static_cast<long long>(raw.vertices.size());
        if (index == 0) {
          ctx.fail_at(line,
                      "face index '0' is invalid (OBJ indices start at 1) in " + in_quotes(full));
        }
        // negative indices count back from the last vertex defined so far
        const long long resolved = index > 0 ? index - 1 : defined + index;
        if (resolved < 0) {
          ctx.fail_at(line, "face index " + in_quotes(tok) + " out of range: only " +
                                std::to_string(defined) + " vertices are defined before it");
        }
        if (resolved > 0x7fffffffLL - 1) {
          ctx.fail_at(line, "face index " + in_quotes(tok) + " out of range");
        }
        polygon.push_back(static_cast<int>(resolved));
      }
      if (polygon.size() < 3) {
        ctx.fail_at(line, "face needs at least 3 vertices, got " + std::to_string(polygon.size()) +
                              " in " + in_quotes(full));
      }
      // fan triangulation around the first corner
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
        raw.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
        raw.tri_line.push_back(line);
      }
    } else if (kw == "vt" || kw == "vn" || kw == "vp" || kw == "o" || kw == "g" || kw == "s" ||
               kw == "usemtl" || kw == "mtllib" || kw == "l" || kw == "p") {
      continue;
    } else {
      if (unknown_lines++ == 0) {
        first_unknown = std::string(kw);
        first_unknown_line = line;
      }
    }
  }
  if (unknown_lines > 0) {
    warnings.push_back(ctx.warning("ignored " + std::to_string(unknown_lines) +
                                   " line(s) with unsupported statements, " + "the first " +
                                   in_quotes(first_unknown) + " at line " +
                                   std::to_string(first_unknown_line)));
  }
  // positive indices may point forward; check them against the final vertex count
  const auto nv = static_cast<int>(raw.vertices.size());
  for (std::size_t t = 0; t < raw.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (raw.triangles[t][k] >= nv && nv > 0) {
        ctx.fail_at(raw.tri_line[t], "face index '" + std::to_string(raw.triangles[t][k] + 1) +
                                         "' out of range: the file has " + std::to_string(nv) +
                                         " vertices");
      }
    }
  }
  return raw;
}

// ---------------------------------------------------------------- OFF

RawMesh parse_off(const Context& ctx, std::string_view text, std::vector<std::string>& warnings) {
  RawMesh raw;
  LineReader reader(text);
  std::string_view full;
  // next line with content after comments are removed; false at the end of the file
  auto next_content = [&](std::string_view& content) {
    while (reader.next(full)) {
      content = strip_comment(full);
      if (!content.empty()) return true;
    }
    return false;
  };

  // header keyword: [ST][C][N]OFF (extra per-vertex values ignored); 4OFF and nOFF are other
  // dimensions, BINARY is not supported
  std::string_view rest;
  if (!next_content(rest)) ctx.fail("empty mesh: no 'OFF' header and no vertices");
  const int header_line = reader.line_number();
  const std::string_view keyword = next_token(rest);
  const bool off_suffix = keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF";
  const std::string_view prefix = off_suffix ? keyword.substr(0, keyword.size() - 3) : "";
  if (!off_suffix) {
    ctx.fail_at(header_line, "missing 'OFF' header, found " + in_quotes(full));
  }
  if (prefix.find_first_not_of("STCN") != std::string_view::npos) {
    ctx.fail_at(header_line, "unsupported OFF variant " + in_quotes(keyword) +
                                 " (only 3-D OFF, optionally with colours/normals)");
  }
  {
    std::string_view probe = rest;
    if (iequals(next_token(probe), "BINARY")) {
      ctx.fail_at(header_line, "binary OFF is not supported");
    }
  }

  // counts: nv nf [ne], on the header line or the next content line
  int counts_line = header_line;
  std::string_view counts_full = full;
  if (strip_comment(rest).empty()) {
    if (!next_content(rest)) ctx.fail("empty mesh: the file ends after the 'OFF' header");
    counts_line = reader.line_number();
    counts_full = full;
  }
  long long nv = 0, nf = 0;
  {
    const std::string_view a = next_token(rest), b = next_token(rest);
    if (!parse_integer(a, nv) || !parse_integer(b, nf) || nv < 0 || nf < 0) {
      ctx.fail_at(counts_line,
                  "cannot parse the vertex and face counts in " + in_quotes(counts_full));
    }
  }
  if (nv == 0) ctx.fail_at(counts_line, "empty mesh: the header declares 0 vertices");
  if (nf == 0) ctx.fail_at(counts_line, "empty mesh: the header declares 0 faces");
  if (nv > 0x7ffffffeLL || nf > 0x7ffffffeLL) {
    ctx.fail_at(counts_line, "vertex or face count too large in " + in_quotes(counts_full));
  }
  // reserve no more than the file can hold (each entry needs a few bytes)
  const auto cap = static_cast<long long>(text.size() / 6 + 1);
  raw.vertices.reserve(static_cast<std::size_t>(std::min(nv, cap)));
  raw.triangles.reserve(static_cast<std::size_t>(std::min(nf, cap)));

  for (long long i = 0; i < nv; ++i) {
    if (!next_content(rest)) {
      ctx.fail("the file ends after " + std::to_string(i) + " of " + std::to_string(nv) +
               " vertices (declared at line " + std::to_string(counts_line) + ")");
    }
    const int line = reader.line_number();
    double xyz[3];
    std::string_view toks[3];
    const int got = read_coordinates(ctx, line, full, "vertex", rest, xyz, toks);
    if (got < 3) {
      ctx.fail_at(line, "vertex needs 3 coordinates, got " + std::to_string(got) + " in " +
                            in_quotes(full));
    }
    const auto what = [&] { return "vertex " + std::to_string(i) + " (0-based)"; };
    raw.vertices.push_back(checked_vertex(ctx, line, what, xyz, toks));
  }

  std::vector<int> polygon;
  for (long long f = 0; f < nf; ++f) {
    if (!next_content(rest)) {
      ctx.fail("the file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
               " faces (declared at line " + std::to_string(counts_line) + ")");
    }
    const int line = reader.line_number();
    const std::string_view count_tok = next_token(rest);
    long long k = 0;
    if (!parse_integer(count_tok, k)) {
      ctx.fail_at(line, "cannot parse the face vertex count " + in_quotes(count_tok) + " in " +
                            in_quotes(full));
    }
    if (k < 3) {
      ctx.fail_at(line, "face needs at least 3 vertices, got " + in_quotes(count_tok) + " in " +
                            in_quotes(full));
    }
    polygon.clear();
    for (long long j = 0; j < k; ++j) {
      const std::string_view tok = next_token(rest);
      long long index = 0;
      if (tok.empty()) {
        ctx.fail_at(line, "face declares " + std::to_string(k) + " vertices but lists " +
                              std::to_string(j) + " in " + in_quotes(full));
      }
      if (!parse_integer(tok, index)) {
        ctx.fail_at(line, "cannot parse face index " + in_quotes(tok) + " in " + in_quotes(full));
      }
      if (index < 0 || index >= nv) {
        ctx.fail_at(line, "face index " + in_quotes(tok) + " out of range: the file has " +
                              std::to_string(nv) + " vertices (OFF indices start at 0)");
      }
      polygon.push_back(static_cast<int>(index));
    }
    // anything after the indices (a face colour) is ignored
    for (std::size_t j = 1; j + 1 < polygon.size(); ++j) {
      raw.triangles.emplace_back(polygon[0], polygon[j], polygon[j + 1]);
      raw.tri_line.push_back(line);
    }
  }
  int extra_lines = 0;
  while (next_content(rest)) ++extra_lines;
  if (extra_lines > 0) {
    warnings.push_back(ctx.warning("ignored " + std::to_string(extra_lines) +
                                   " line(s) after the last of the " + std::to_string(nf) +
                                   " declared faces"));
  }
  return raw;
}

// ---------------------------------------------------------------- STL

// exact-position vertex merging for STL triangle soup (-0 and +0 are the same position)
class VertexMerger {
 public:
  explicit VertexMerger(RawMesh& raw) : raw_(raw) {}

  int index_of(const Eigen::Vector3d& p) {
    Key key;
    for (int k = 0; k < 3; ++k) key.bits[k] = std::bit_cast<std::uint64_t>(p[k] + 0.0);
    const auto [it, inserted] = map_.try_emplace(key, static_cast<int>(raw_.vertices.size()));
    if (inserted) raw_.vertices.push_back(p);
    return it->second;
  }

 private:
  struct Key {
    std::uint64_t bits[3];
    bool operator==(const Key& o) const {
      return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2];
    }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ULL;  // FNV-1a style mixing of the three words
      for (std::uint64_t w : k.bits) {
        h ^= w + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
        h *= 1099511628211ULL;
      }
      return static_cast<std::size_t>(h);
    }
  };
  RawMesh& raw_;
  std::unordered_map<Key, int, KeyHash> map_;
};

std::uint32_t read_u32_le(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

float read_f32_le(const unsigned char* p) { return std::bit_cast<float>(read_u32_le(p)); }

bool starts_with_solid(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size() && (is_space(text[i]) || text[i] == '\n')) ++i;
  return text.size() - i >= 5 && iequals(text.substr(i, 5), "solid");
}

RawMesh parse_stl_binary(const Context& ctx, std::string_view data, std::uint32_t n) {
  RawMesh raw;
  raw.triangles.reserve(n);
  VertexMerger merger(raw);
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  for (std::uint32_t t = 0; t < n; ++t) {
    // 50 bytes per triangle: normal (ignored), 3 vertices, attribute count (ignored)
    const std::size_t offset = 84 + 50 * static_cast<std::size_t>(t);
    Eigen::Vector3i tri;
    for (int j = 0; j < 3; ++j) {
      const std::size_t at = offset + 12 + 12 * static_cast<std::size_t>(j);
      Eigen::Vector3d v;
      for (int k = 0; k < 3; ++k) {
        const double x = read_f32_le(bytes + at + 4 * static_cast<std::size_t>(k));
        if (!std::isfinite(x)) {
          ctx.fail("triangle " + std::to_string(t + 1) + " vertex " + std::to_string(j + 1) +
                   " (byte offset " + std::to_string(at) + ") has non-finite coordinate '" +
                   number(x) + "'");
        }
        v[k] = x * ctx.scale;
        if (!std::isfinite(v[k])) {
          ctx.fail("triangle " + std::to_string(t + 1) + " vertex " + std::to_string(j + 1) +
                   " coordinate '" + number(x) + "' is not finite after scale " +
                   number(ctx.scale));
        }
      }
      tri[j] = merger.index_of(v);
    }
    raw.triangles.push_back(tri);
    raw.tri_line.push_back(0);
  }
  return raw;
}

RawMesh parse_stl_ascii(const Context& ctx, std::string_view text) {
  RawMesh raw;
  VertexMerger merger(raw);
  LineReader reader(text);
  std::string_view full;
  bool in_loop = false;
  int loop_line = 0, facets = 0;
  std::vector<int> loop;
  auto fail_at = [&](int line, const std::string& problem) { ctx.fail_at(line, problem); };
  while (reader.next(full)) {
    const int line = reader.line_number();
    std::string_view rest = full;
    const std::string_view kw = next_token(rest);
    if (kw.empty()) continue;
    if (iequals(kw, "solid") || iequals(kw, "endsolid") || iequals(kw, "endfacet")) {
      continue;  // names and closing keywords carry no geometry
    } else if (iequals(kw, "facet")) {
      ++facets;  // the stored normal is ignored: the vertex order defines the side
    } else if (iequals(kw, "outer")) {
      if (in_loop) fail_at(line, "'outer loop' inside an open loop (missing 'endloop')");
      in_loop = true;
      loop_line = line;
      loop.clear();
    } else if (iequals(kw, "vertex")) {
      if (!in_loop) fail_at(line, "'vertex' outside 'outer loop' in " + in_quotes(full));
      double xyz[3];
      std::string_view toks[3];
      if (read_coordinates(ctx, line, full, "vertex", rest, xyz, toks) < 3 ||
          !next_token(rest).empty()) {
        fail_at(line, "a vertex needs exactly 3 coordinates in " + in_quotes(full));
      }
      const auto what = [&] {
        return "facet " + std::to_string(facets) + " vertex " + std::to_string(loop.size() + 1);
      };
      loop.push_back(merger.index_of(checked_vertex(ctx, line, what, xyz, toks)));
    } else if (iequals(kw, "endloop")) {
      if (!in_loop) fail_at(line, "'endloop' without 'outer loop'");
      if (loop.size() < 3) {
        fail_at(line, "facet has " + std::to_string(loop.size()) + " vertices (needs 3)");
      }
      for (std::size_t j = 1; j + 1 < loop.size(); ++j) {
        raw.triangles.emplace_back(loop[0], loop[j], loop[j + 1]);
        raw.tri_line.push_back(loop_line);
      }
      in_loop = false;
    } else {
      fail_at(line, "unexpected " + in_quotes(kw) +
                        " in ascii STL (expected solid, facet, outer loop, vertex, endloop, "
                        "endfacet or endsolid)");
    }
  }
  if (in_loop) {
    ctx.fail("the file ends inside the facet opened at line " + std::to_string(loop_line) +
             " (missing 'endloop')");
  }
  if (raw.triangles.empty()) ctx.fail("empty mesh: ascii STL without facets");
  return raw;
}

RawMesh parse_stl(const Context& ctx, std::string_view data, std::vector<std::string>& warnings) {
  const std::size_t size = data.size();
  const bool solid = starts_with_solid(data);
  if (size < 84) {
    if (solid) return parse_stl_ascii(ctx, data);
    ctx.fail("not a valid STL: it does not start with 'solid' (ascii) and has " +
             std::to_string(size) + " bytes (binary STL needs at least 84)");
  }
  const std::uint32_t n = read_u32_le(reinterpret_cast<const unsigned char*>(data.data()) + 80);
  const std::uint64_t expected = 84 + 50 * static_cast<std::uint64_t>(n);
  // the size test comes first: binary files often start with "solid" too
  if (size == expected) {
    if (n == 0) ctx.fail("empty mesh: binary STL with 0 triangles");
    return parse_stl_binary(ctx, data, n);
  }
  // text never holds NUL bytes; binary STL practically always does (attribute bytes, zeros)
  const bool binary_bytes = std::memchr(data.data(), '\0', size) != nullptr;
  if (solid && !binary_bytes) return parse_stl_ascii(ctx, data);
  if (size > expected) {
    warnings.push_back(ctx.warning("binary STL: ignored " + std::to_string(size - expected) +
                                   " bytes after the last of " + std::to_string(n) + " triangles"));
    if (n == 0) ctx.fail("empty mesh: binary STL with 0 triangles");
    return parse_stl_binary(ctx, data, n);
  }
  ctx.fail(std::string(solid ? "starts with 'solid' but holds binary data, and"
                             : "not a valid STL: it does not start with 'solid' (ascii) and") +
           " as binary STL it is truncated: the header count needs 84 + 50 * " + std::to_string(n) +
           " = " + std::to_string(expected) + " bytes, the file has " + std::to_string(size));
}

// ---------------------------------------------------------------- file access

std::string read_whole_file(const Context& ctx) {
  std::error_code ec;
  const fs::file_status st = fs::status(ctx.path, ec);
  if (st.type() == fs::file_type::not_found) ctx.fail("file not found");
  if (ec) ctx.fail("cannot access the file: " + ec.message());
  if (st.type() == fs::file_type::directory) ctx.fail("cannot read: it is a directory");
  std::FILE* f = std::fopen(ctx.path.c_str(), "rb");
  if (!f) ctx.fail(std::string("cannot open the file: ") + std::strerror(errno));
  std::string data;
  char buf[1 << 16];
  for (;;) {
    const std::size_t got = std::fread(buf, 1, sizeof buf, f);
    data.append(buf, got);
    if (got < sizeof buf) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) ctx.fail(std::string("cannot read the file: ") + std::strerror(err));
  return data;
}

// ---------------------------------------------------------------- clean-up

TriangleMesh finish(const Context& ctx, RawMesh raw, std::vector<std::string>& warnings) {
  if (raw.vertices.empty()) ctx.fail("empty mesh: no vertices");
  if (raw.triangles.empty()) {
    ctx.fail("empty mesh: no faces (" + std::to_string(raw.vertices.size()) + " vertices)");
  }
  const auto nv = static_cast<int>(raw.vertices.size());
  for (const Eigen::Vector3i& t : raw.triangles) GS_CHECK(t.minCoeff() >= 0 && t.maxCoeff() < nv);

  // classify faces; the zero-area threshold is relative to the bbox diagonal (scale-free)
  Eigen::Vector3d lo = raw.vertices[0], hi = raw.vertices[0];
  for (const Eigen::Vector3d& v : raw.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  // area <= 1e-12 d^2 tested as (area / d) / d so that huge coordinates do not overflow d^2
  const double diag = (hi - lo).stableNorm();
  auto is_zero_area = [diag](double area) {
    return diag > 0.0 ? (area / diag) / diag <= 1e-12 : area <= 0.0;
  };
  enum Kind : unsigned char { kGood, kRepeated, kNonFinite, kZeroArea };
  std::vector<unsigned char> kind(raw.triangles.size(), kGood);
  int repeated = 0, nonfinite = 0, zero = 0;
  for (std::size_t i = 0; i < raw.triangles.size(); ++i) {
    const Eigen::Vector3i& t = raw.triangles[i];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      kind[i] = kRepeated;
      ++repeated;
      continue;
    }
    const Eigen::Vector3d& a = raw.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d n = (raw.vertices[static_cast<std::size_t>(t[1])] - a)
                                  .cross(raw.vertices[static_cast<std::size_t>(t[2])] - a);
    double area = 0.5 * n.norm();
    if (!std::isfinite(area) && n.allFinite()) area = 0.5 * n.stableNorm();  // |n|^2 overflowed
    if (!std::isfinite(area)) {
      kind[i] = kNonFinite;
      ++nonfinite;
    } else if (is_zero_area(area)) {
      kind[i] = kZeroArea;
      ++zero;
    }
  }
  const int num_faces = static_cast<int>(raw.triangles.size());
  auto kinds_text = [&](int r, int z, int f) {
    std::vector<std::string> parts;
    if (r) parts.push_back(std::to_string(r) + " with a repeated vertex index");
    if (z) parts.push_back(std::to_string(z) + " with zero area");
    if (f) parts.push_back(std::to_string(f) + " with non-finite area");
    std::string s;
    for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? ", " : "") + parts[i];
    return s;
  };
  if (repeated + nonfinite + zero == num_faces) {
    std::string where;
    if (!raw.tri_line.empty() && raw.tri_line[0] > 0) {
      where = ", the first at line " + std::to_string(raw.tri_line[0]);
    }
    ctx.fail("all " + std::to_string(num_faces) + " faces are degenerate (" +
             kinds_text(repeated, zero, nonfinite) + ")" + where);
  }

  // a zero-area face is kept when one of its edges is used by exactly one good face: dropping
  // it would open the mesh there (scans close seams between coincident vertices this way)
  int kept_zero = 0;
  if (zero > 0) {
    // count, over good faces, only the edges that zero-area faces use (few of them)
    auto key = [](int a, int b) {
      return (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
             static_cast<std::uint64_t>(std::max(a, b));
    };
    std::vector<std::uint64_t> probe;
    for (std::size_t i = 0; i < raw.triangles.size(); ++i) {
      if (kind[i] != kZeroArea) continue;
      for (int k = 0; k < 3; ++k) {
        probe.push_back(key(raw.triangles[i][k], raw.triangles[i][(k + 1) % 3]));
      }
    }
    std::sort(probe.begin(), probe.end());
    probe.erase(std::unique(probe.begin(), probe.end()), probe.end());
    std::vector<int> uses(probe.size(), 0);
    for (std::size_t i = 0; i < raw.triangles.size(); ++i) {
      if (kind[i] != kGood) continue;
      for (int k = 0; k < 3; ++k) {
        const std::uint64_t e = key(raw.triangles[i][k], raw.triangles[i][(k + 1) % 3]);
        const auto it = std::lower_bound(probe.begin(), probe.end(), e);
        if (it != probe.end() && *it == e) ++uses[static_cast<std::size_t>(it - probe.begin())];
      }
    }
    for (std::size_t i = 0; i < raw.triangles.size(); ++i) {
      if (kind[i] != kZeroArea) continue;
      for (int k = 0; k < 3; ++k) {
        const std::uint64_t e = key(raw.triangles[i][k], raw.triangles[i][(k + 1) % 3]);
        const auto it = std::lower_bound(probe.begin(), probe.end(), e);
        if (uses[static_cast<std::size_t>(it - probe.begin())] == 1) {
          kind[i] = kGood;
          ++kept_zero;
          break;
        }
      }
    }
  }

  TriangleMesh mesh;
  mesh.vertices = std::move(raw.vertices);
  mesh.triangles.reserve(raw.triangles.size());
  for (std::size_t i = 0; i < raw.triangles.size(); ++i) {
    if (kind[i] == kGood) mesh.triangles.push_back(raw.triangles[i]);
  }
  const int dropped = num_faces - static_cast<int>(mesh.triangles.size());
  if (dropped > 0) {
    warnings.push_back(ctx.warning("dropped " + std::to_string(dropped) + " of " +
                                   std::to_string(num_faces) + " faces as degenerate (" +
                                   kinds_text(repeated, zero - kept_zero, nonfinite) + ")"));
  }
  if (kept_zero > 0) {
    warnings.push_back(ctx.warning(
        "kept " + std::to_string(kept_zero) +
        " zero-area face(s) that close seams between "
        "coincident vertices (dropping them would open the mesh); their normals are undefined"));
  }

  // topology and size checks
  const MeshProperties props = mesh_properties(mesh);
  if (props.boundary_edges > 0) {
    warnings.push_back(ctx.warning("open mesh: " + std::to_string(props.boundary_edges) +
                                   " boundary edges (used by one face only); the volume and "
                                   "volume centroid are not meaningful"));
  }
  if (props.nonmanifold_edges > 0) {
    warnings.push_back(ctx.warning(std::to_string(props.nonmanifold_edges) +
                                   " non-manifold edges (used by more than two faces)"));
  }
  if (props.misoriented_edges > 0) {
    warnings.push_back(ctx.warning(
        std::to_string(props.misoriented_edges) +
        " edges with inconsistent winding (two faces traverse the edge in the same direction): "
        "some normals point the wrong way"));
  }
  if (props.closed && props.misoriented_edges == 0 && props.signed_volume < 0.0) {
    for (Eigen::Vector3i& t : mesh.triangles) std::swap(t[1], t[2]);
    warnings.push_back(ctx.warning("faces were wound inward (signed volume " +
                                   number(props.signed_volume) +
                                   "): flipped all faces so normals point outward"));
  }
  {
    std::vector<char> used(mesh.vertices.size(), 0);
    for (const Eigen::Vector3i& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) used[static_cast<std::size_t>(t[k])] = 1;
    }
    const auto unused = std::count(used.begin(), used.end(), 0);
    if (unused > 0) {
      warnings.push_back(ctx.warning(std::to_string(unused) +
                                     " vertices are not used by any face (kept; they count in "
                                     "the bounding box)"));
    }
  }
  // plausible hand-object sizes: 5 mm to 3 m
  const std::string units =
      ctx.scale == 1.0 ? "(file units)" : "(m after scale " + number(ctx.scale) + ")";
  if (props.max_extent > 3.0) {
    warnings.push_back(ctx.warning("extent " + extent_text(props.max_extent) + " " + units +
                                   " looks like millimetres or centimetres: use scale (0.001 "
                                   "for mm, 0.01 for cm); objects above 3 m are implausible"));
  } else if (props.max_extent < 0.005) {
    warnings.push_back(ctx.warning("extent " + extent_text(props.max_extent) + " " + units +
                                   " is below 5 mm, implausibly small for a grasped object: "
                                   "check the units and use scale"));
  }
  return mesh;
}

}  // namespace

MeshLoadResult load_mesh(const std::string& path, const MeshLoadOptions& options) {
  Context ctx{path, options.scale};
  if (!std::isfinite(options.scale) || options.scale <= 0.0) {
    ctx.fail("scale option '" + number(options.scale) + "' must be finite and > 0");
  }
  // format from the extension, before touching the file contents
  const fs::path p(path);
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".obj" && ext != ".stl" && ext != ".off") {
    // report a missing file first: it is the more basic problem
    std::error_code ec;
    if (fs::status(path, ec).type() == fs::file_type::not_found) ctx.fail("file not found");
    ctx.fail("unknown mesh format " + in_quotes(p.extension().string()) +
             " (supported: .obj, .stl, .off)");
  }
  const std::string data = read_whole_file(ctx);
  if (data.empty()) ctx.fail("empty mesh: the file is empty (0 bytes)");

  MeshLoadResult result;
  RawMesh raw;
  if (ext == ".obj") {
    raw = parse_obj(ctx, data, result.warnings);
  } else if (ext == ".off") {
    raw = parse_off(ctx, data, result.warnings);
  } else {
    raw = parse_stl(ctx, data, result.warnings);
  }
  result.mesh = finish(ctx, std::move(raw), result.warnings);
  result.mesh.name = p.stem().string();
  return result;
}

}  // namespace gs
