// Fast triangle-soup readers. The whole file is read into memory once and parsed with
// std::from_chars (ASCII) or memcpy (binary): CGAL's stream-based PLY reader spends
// ~9 s on a 2-million-triangle file, this spends a fraction of a second.
#include "trueseams/validate/triangle_soup.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include "trueseams/util/error.h"

namespace trueseams::validate {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

// ---------------------------------------------------------------------------------------
// ASCII tokenizer with line numbers (for PLY ascii and STL ascii).
struct TextCursor {
  const char* p;
  const char* end;
  std::size_t line = 1;
  const std::string* file;

  void skipSpace() {
    while (p < end && isSpace(*p)) {
      if (*p == '\n') ++line;
      ++p;
    }
  }
  bool atEnd() {
    skipSpace();
    return p >= end;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(*file, "line " + std::to_string(line), what);
  }
  std::string_view token() {
    skipSpace();
    const char* b = p;
    while (p < end && !isSpace(*p)) ++p;
    return std::string_view(b, static_cast<std::size_t>(p - b));
  }
  double number(const char* what) {
    skipSpace();
    if (p >= end) fail(std::string("unexpected end of file, expected ") + what);
    double v = 0;
    const char* b = p;
    if (*b == '+') ++b;  // from_chars rejects a leading '+'
    auto r = std::from_chars(b, end, v);
    if (r.ec != std::errc() || (r.ptr < end && !isSpace(*r.ptr))) {
      std::string_view bad = token();
      fail(std::string("expected ") + what + ", found '" + std::string(bad.substr(0, 40)) + "'");
    }
    p = r.ptr;
    return v;
  }
};

void checkFinite(const std::array<double, 3>& q, const std::string& file, const std::string& where) {
  if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2]))
    throw InputError(file, where, "vertex coordinate is not a finite number");
}

// ---------------------------------------------------------------------------------------
// PLY
enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool plyType(const std::string& s, PlyType& t) {
  static const std::map<std::string, PlyType> names = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},      {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},    {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},  {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},    {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  auto it = names.find(s);
  if (it == names.end()) return false;
  t = it->second;
  return true;
}

std::size_t plySize(PlyType t) {
  switch (t) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 1;
}

bool isFloatType(PlyType t) { return t == PlyType::Float32 || t == PlyType::Float64; }

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;
  bool isList = false;
  PlyType countType = PlyType::UInt8;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> props;
};

template <typename T>
T loadBinary(const char* p, bool swap) {
  T v;
  if (!swap) {
    std::memcpy(&v, p, sizeof(T));
  } else {
    char tmp[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) tmp[i] = p[sizeof(T) - 1 - i];
    std::memcpy(&v, tmp, sizeof(T));
  }
  return v;
}

double decodeBinary(const char* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::Int8: return static_cast<double>(static_cast<std::int8_t>(*p));
    case PlyType::UInt8: return static_cast<double>(static_cast<std::uint8_t>(*p));
    case PlyType::Int16: return loadBinary<std::int16_t>(p, swap);
    case PlyType::UInt16: return loadBinary<std::uint16_t>(p, swap);
    case PlyType::Int32: return loadBinary<std::int32_t>(p, swap);
    case PlyType::UInt32: return loadBinary<std::uint32_t>(p, swap);
    case PlyType::Float32: return loadBinary<float>(p, swap);
    case PlyType::Float64: return loadBinary<double>(p, swap);
  }
  return 0;
}

// Reads PLY values either from text or binary, with a location for error messages.
struct PlyReader {
  const std::string& file;
  bool binary;
  bool swap;
  TextCursor text;
  const char* data;
  std::size_t size;
  std::size_t pos;
  std::string elementName;
  std::size_t elementIndex = 0;

  std::string where() const {
    if (!binary) return "line " + std::to_string(text.line);
    return elementName + " " + std::to_string(elementIndex) + " (byte " + std::to_string(pos) + ")";
  }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(file, where(), what); }

  double value(PlyType t) {
    if (!binary) return text.number(isFloatType(t) ? "a number" : "an integer");
    const std::size_t n = plySize(t);
    if (pos + n > size) fail("file ends early: expected " + std::to_string(n) + " more bytes");
    double v = decodeBinary(data + pos, t, swap);
    pos += n;
    return v;
  }
};

void parsePly(const std::string& file, const std::string& bytes, TriangleSoup& soup) {
  // Header.
  std::size_t lineNo = 0, pos = 0;
  auto nextLine = [&](std::string& line) -> bool {
    if (pos >= bytes.size()) return false;
    std::size_t e = bytes.find('\n', pos);
    if (e == std::string::npos) e = bytes.size();
    line = bytes.substr(pos, e - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = e + 1;
    ++lineNo;
    return true;
  };
  auto hfail = [&](const std::string& what) {
    throw InputError(file, "line " + std::to_string(lineNo), what);
  };
  std::string line;
  if (!nextLine(line) || line != "ply") {
    lineNo = 1;
    hfail("expected the PLY magic line 'ply'");
  }
  std::string format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (nextLine(line)) {
    std::istringstream ls(line);
    std::string kw;
    ls >> kw;
    if (kw.empty() || kw == "comment" || kw == "obj_info") continue;
    if (kw == "format") {
      std::string version;
      ls >> format >> version;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        hfail("expected format ascii, binary_little_endian or binary_big_endian, found '" + format + "'");
    } else if (kw == "element") {
      PlyElement el;
      long long count = -1;
      ls >> el.name >> count;
      if (el.name.empty() || count < 0) hfail("expected 'element NAME COUNT'");
      // A second vertex (or face) element would resize the mesh under its attributes
      // (fuzz_soup).
      for (const auto& other : elements)
        if (other.name == el.name && (el.name == "vertex" || el.name == "face"))
          hfail("a second '" + el.name + "' element");
      el.count = static_cast<std::size_t>(count);
      elements.push_back(el);
    } else if (kw == "property") {
      if (elements.empty()) hfail("property before any element");
      PlyProperty pr;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, it;
        ls >> ct >> it >> pr.name;
        pr.isList = true;
        if (!plyType(ct, pr.countType) || !plyType(it, pr.type) || pr.name.empty())
          hfail("expected 'property list COUNT_TYPE INDEX_TYPE NAME'");
        if (isFloatType(pr.countType)) hfail("list count type must be an integer type");
      } else {
        ls >> pr.name;
        if (!plyType(t, pr.type) || pr.name.empty()) hfail("unknown property type '" + t + "'");
      }
      elements.back().props.push_back(pr);
    } else if (kw == "end_header") {
      ended = true;
      break;
    } else {
      hfail("unexpected header keyword '" + kw + "'");
    }
  }
  if (!ended) hfail("file ends before 'end_header'");
  if (format.empty()) hfail("no 'format' line in the header");
  // An element with properties takes at least a byte: larger counts are refused before
  // anything is allocated (fuzz_soup: a count of 9e18 spun for minutes).
  for (const PlyElement& el : elements)
    if (!el.props.empty() && el.count > bytes.size() - std::min(pos, bytes.size()))
      throw InputError(file, "header", "element '" + el.name + "' claims " + std::to_string(el.count) +
                                           " entries, more than the file's " + std::to_string(bytes.size() - pos) +
                                           " bytes of data can hold");

  PlyReader rd{file, format != "ascii", false, TextCursor{nullptr, nullptr, 1, &file}, bytes.data(), bytes.size(), pos, std::string(), 0};
  const bool littleHost = [] { std::uint16_t one = 1; char c; std::memcpy(&c, &one, 1); return c == 1; }();
  rd.swap = (format == "binary_little_endian") != littleHost;
  if (!rd.binary) rd.text = TextCursor{bytes.data() + pos, bytes.data() + bytes.size(), lineNo + 1, &file};

  bool haveVertices = false, haveFaces = false;
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::array<double, 3>> points;
  for (const PlyElement& el : elements) {
    rd.elementName = el.name;
    const bool isVertex = el.name == "vertex";
    const bool isFace = el.name == "face";
    // Property slots: -1 unknown; xyz 0-2; colour 3-5; piece 6; height 7; side 8; indices 9.
    std::vector<int> slot(el.props.size(), -1);
    bool hasColor = false, hasPiece = false, hasHeight = false, hasSide = false, hasIdx = false;
    int xyz = 0;
    bool colorIsFloat = false;
    for (std::size_t i = 0; i < el.props.size(); ++i) {
      const PlyProperty& pr = el.props[i];
      const std::string& n = pr.name;
      if (pr.isList) {
        if (isFace && (n == "vertex_indices" || n == "vertex_index")) slot[i] = 9, hasIdx = true;
        continue;
      }
      if (isVertex && (n == "x" || n == "y" || n == "z")) slot[i] = n[0] - 'x', ++xyz;
      else if (n == "red" || n == "r") slot[i] = 3, hasColor = true, colorIsFloat = isFloatType(pr.type);
      else if (n == "green" || n == "g") slot[i] = 4;
      else if (n == "blue" || n == "b") slot[i] = 5;
      else if (n == "piece") slot[i] = 6, hasPiece = true;
      else if (isVertex && (n == "h" || n == "height")) slot[i] = 7, hasHeight = true;
      else if (n == "side") slot[i] = 8, hasSide = true;
    }
    if (isVertex) {
      if (xyz != 3) throw InputError(file, "header", "element 'vertex' needs float properties x, y and z");
      haveVertices = true;
      points.resize(el.count);
      if (hasColor) soup.vertexColor.assign(el.count, {200, 200, 200});
      if (hasPiece) soup.vertexPiece.assign(el.count, 0);
      if (hasHeight) soup.vertexHeight.assign(el.count, 0.f);
      if (hasSide) soup.vertexSide.assign(el.count, 0);
    }
    if (isFace) {
      if (!hasIdx) throw InputError(file, "header", "element 'face' needs a list property 'vertex_indices'");
      haveFaces = true;
      faces.reserve(el.count);
      if (hasPiece) soup.facePiece.reserve(el.count);
      if (hasSide) soup.faceSide.reserve(el.count);
      if (hasColor) soup.faceColor.reserve(el.count);
    }
    std::uint32_t poly[256];
    if (el.props.empty()) continue;  // holds no data, whatever its count
    for (std::size_t e = 0; e < el.count; ++e) {
      rd.elementIndex = e;
      double vals[9] = {0, 0, 0, 200, 200, 200, 0, 0, 0};
      std::size_t polyN = 0;
      for (std::size_t i = 0; i < el.props.size(); ++i) {
        const PlyProperty& pr = el.props[i];
        if (pr.isList) {
          const double c = rd.value(pr.countType);
          if (c < 0 || c > 1e6) rd.fail("list length " + std::to_string(c) + " is not valid");
          const std::size_t cnt = static_cast<std::size_t>(c);
          if (slot[i] == 9 && cnt > 256) rd.fail("a face with more than 256 corners");
          for (std::size_t k = 0; k < cnt; ++k) {
            const double v = rd.value(pr.type);
            if (slot[i] == 9) {
              if (v < 0 || v >= static_cast<double>(points.size()) || v != std::floor(v)) {
                char text[32];  // %g: v may be beyond any integer type (fuzz_soup)
                std::snprintf(text, sizeof text, "%.15g", v);
                rd.fail("vertex index " + std::string(text) + " out of range 0.." +
                        std::to_string(points.size() == 0 ? 0 : points.size() - 1));
              }
              poly[k] = static_cast<std::uint32_t>(v);
            }
          }
          if (slot[i] == 9) polyN = cnt;
        } else {
          const double v = rd.value(pr.type);
          if (slot[i] >= 0) vals[slot[i]] = v;
        }
      }
      // Colours, labels and heights become uint8, int32 and float: they must fit (fuzz_soup:
      // an int property of 8.9e109 in an ASCII file).
      for (int k = 3; k <= 8; ++k)
        if (!(std::abs(vals[k]) <= 2147483647.0)) rd.fail("a colour, piece, side or height value is out of range");
      if (isVertex) {
        std::array<double, 3> q{vals[0], vals[1], vals[2]};
        if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2]))
          rd.fail("vertex coordinate is not a finite number");
        points[e] = q;
        if (hasColor) {
          const double s = colorIsFloat ? 255.0 : 1.0;
          for (int k = 0; k < 3; ++k)
            soup.vertexColor[e][k] = static_cast<std::uint8_t>(std::clamp(vals[3 + k] * s, 0.0, 255.0));
        }
        if (hasPiece) soup.vertexPiece[e] = static_cast<std::int32_t>(vals[6]);
        if (hasHeight) soup.vertexHeight[e] = static_cast<float>(vals[7]);
        if (hasSide) soup.vertexSide[e] = static_cast<std::int32_t>(vals[8]);
      } else if (isFace) {
        if (polyN < 3) rd.fail("a face needs at least 3 vertex indices, found " + std::to_string(polyN));
        for (std::size_t k = 1; k + 1 < polyN; ++k) {
          faces.push_back({poly[0], poly[k], poly[k + 1]});
          if (hasPiece) soup.facePiece.push_back(static_cast<std::int32_t>(vals[6]));
          if (hasSide) soup.faceSide.push_back(static_cast<std::int32_t>(vals[8]));
          if (hasColor) {
            const double s = colorIsFloat ? 255.0 : 1.0;
            std::array<std::uint8_t, 3> c;
            for (int q = 0; q < 3; ++q) c[q] = static_cast<std::uint8_t>(std::clamp(vals[3 + q] * s, 0.0, 255.0));
            soup.faceColor.push_back(c);
          }
        }
      }
    }
  }
  if (!haveVertices) throw InputError(file, "header", "no 'vertex' element");
  if (!haveFaces) throw InputError(file, "header", "no 'face' element");
  soup.points = std::move(points);
  soup.faces = std::move(faces);
  soup.format = rd.binary ? "ply-binary" : "ply-ascii";
}

// ---------------------------------------------------------------------------------------
// OBJ
void parseObj(const std::string& file, const std::string& bytes, TriangleSoup& soup) {
  const char* p = bytes.data();
  const char* end = p + bytes.size();
  std::size_t lineNo = 0;
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::uint8_t, 3>> colors;
  bool anyColor = false;
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::int32_t> facePiece;
  std::vector<std::string> names;
  std::unordered_map<std::string, int> nameIndex;
  int current = -1;
  bool anyGroup = false;
  std::vector<long long> poly;
  while (p < end) {
    const char* e = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (!e) e = end;
    ++lineNo;
    TextCursor tc{p, e, lineNo, &file};
    p = e + 1;
    std::string_view kw = tc.token();
    if (kw.empty() || kw[0] == '#') continue;
    if (kw == "v") {
      std::array<double, 3> q{tc.number("x coordinate"), tc.number("y coordinate"), tc.number("z coordinate")};
      checkFinite(q, file, "line " + std::to_string(lineNo));
      points.push_back(q);
      std::array<std::uint8_t, 3> c{200, 200, 200};
      if (!tc.atEnd()) {
        double r = tc.number("a colour or w");
        if (!tc.atEnd()) {
          double g = tc.number("green"), b = tc.number("blue");
          const double s = (r > 1 || g > 1 || b > 1) ? 1.0 : 255.0;
          c = {static_cast<std::uint8_t>(std::clamp(r * s, 0.0, 255.0)),
               static_cast<std::uint8_t>(std::clamp(g * s, 0.0, 255.0)),
               static_cast<std::uint8_t>(std::clamp(b * s, 0.0, 255.0))};
          anyColor = true;
        }
      }
      colors.push_back(c);
    } else if (kw == "f") {
      poly.clear();
      while (!tc.atEnd()) {
        std::string_view t = tc.token();
        long long idx = 0;
        const char* b = t.data();
        auto r = std::from_chars(b, t.data() + t.size(), idx);
        if (r.ec != std::errc() || (r.ptr != t.data() + t.size() && *r.ptr != '/'))
          tc.fail("expected a vertex index, found '" + std::string(t.substr(0, 40)) + "'");
        const long long n = static_cast<long long>(points.size());
        long long v = idx > 0 ? idx - 1 : n + idx;
        if (idx == 0 || v < 0 || v >= n)
          tc.fail("vertex index " + std::to_string(idx) + " out of range (" + std::to_string(n) + " vertices so far)");
        poly.push_back(v);
      }
      if (poly.size() < 3) tc.fail("a face needs at least 3 vertices, found " + std::to_string(poly.size()));
      for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
        faces.push_back({static_cast<std::uint32_t>(poly[0]), static_cast<std::uint32_t>(poly[k]),
                         static_cast<std::uint32_t>(poly[k + 1])});
        facePiece.push_back(current);
      }
    } else if (kw == "g" || kw == "o") {
      tc.skipSpace();
      std::string name(tc.p, static_cast<std::size_t>(tc.end - tc.p));
      while (!name.empty() && isSpace(name.back())) name.pop_back();
      if (name.empty()) name = "default";
      auto it = nameIndex.find(name);
      if (it == nameIndex.end()) {
        it = nameIndex.emplace(name, static_cast<int>(names.size())).first;
        names.push_back(name);
      }
      current = it->second;
      anyGroup = true;
    }
    // vt, vn, l, p, s, usemtl, mtllib and other statements carry nothing the checks use.
  }
  if (faces.empty()) throw InputError(file, "", "no faces ('f' lines) found");
  if (anyGroup) {
    int fallback = -1;
    for (auto& fp : facePiece)
      if (fp < 0) {
        if (fallback < 0) fallback = static_cast<int>(names.size()), names.push_back("default");
        fp = fallback;
      }
    soup.facePiece = std::move(facePiece);
    soup.pieceNames = std::move(names);
  }
  if (anyColor) soup.vertexColor = std::move(colors);
  soup.points = std::move(points);
  soup.faces = std::move(faces);
  soup.format = "obj";
}

// ---------------------------------------------------------------------------------------
// STL
void indexFromCorners(std::vector<std::array<double, 3>>& corners, TriangleSoup& soup) {
  std::vector<std::uint32_t> canon = weldExactDuplicates(corners);
  std::vector<std::uint32_t> remap(corners.size(), UINT32_MAX);
  std::vector<std::array<double, 3>> points;
  points.reserve(corners.size() / 4);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const std::uint32_t c = canon[i];
    if (remap[c] == UINT32_MAX) {
      remap[c] = static_cast<std::uint32_t>(points.size());
      points.push_back(corners[c]);
    }
    remap[i] = remap[c];
  }
  std::vector<std::array<std::uint32_t, 3>> faces(corners.size() / 3);
  for (std::size_t f = 0; f < faces.size(); ++f) faces[f] = {remap[3 * f], remap[3 * f + 1], remap[3 * f + 2]};
  soup.points = std::move(points);
  soup.faces = std::move(faces);
}

void parseStl(const std::string& file, const std::string& bytes, TriangleSoup& soup) {
  std::vector<std::array<double, 3>> corners;
  bool binary = false;
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    binary = bytes.size() == 84 + 50ull * n;
  }
  if (binary) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    corners.resize(3ull * n);
    for (std::size_t f = 0; f < n; ++f) {
      const char* rec = bytes.data() + 84 + 50 * f + 12;
      for (int k = 0; k < 3; ++k) {
        float xyz[3];
        std::memcpy(xyz, rec + 12 * k, 12);
        corners[3 * f + k] = {xyz[0], xyz[1], xyz[2]};
        checkFinite(corners[3 * f + k], file, "face " + std::to_string(f));
      }
    }
    if (n == 0) throw InputError(file, "", "binary STL with no triangles");
    soup.format = "stl-binary";
  } else {
    TextCursor tc{bytes.data(), bytes.data() + bytes.size(), 1, &file};
    if (tc.token() != "solid")
      throw InputError(file, "line 1",
                       "expected an ASCII STL starting with 'solid', or a binary STL of 84 + 50 N bytes (file has " +
                           std::to_string(bytes.size()) + " bytes)");
    int inFacet = -1;
    while (!tc.atEnd()) {
      std::string_view t = tc.token();
      if (t == "facet") {
        if (inFacet >= 0) tc.fail("'facet' inside a facet");
        inFacet = 0;
      } else if (t == "vertex") {
        if (inFacet < 0) tc.fail("'vertex' outside a facet");
        if (inFacet == 3) tc.fail("a facet with more than 3 vertices");
        std::array<double, 3> q{tc.number("x"), tc.number("y"), tc.number("z")};
        checkFinite(q, file, "line " + std::to_string(tc.line));
        corners.push_back(q);
        ++inFacet;
      } else if (t == "endfacet") {
        if (inFacet != 3) tc.fail("a facet needs exactly 3 vertices");
        inFacet = -1;
      } else if (t == "normal") {
        tc.number("normal x"), tc.number("normal y"), tc.number("normal z");
      }
      // solid NAME, outer loop, endloop, endsolid NAME: structure only.
    }
    if (inFacet >= 0) tc.fail("file ends inside a facet");
    if (corners.empty()) throw InputError(file, "", "ASCII STL with no facets");
    soup.format = "stl-ascii";
  }
  indexFromCorners(corners, soup);
}

}  // namespace

std::vector<std::string> TriangleSoup::attributeNames() const {
  std::vector<std::string> n;
  if (!facePiece.empty()) n.push_back("facePiece");
  if (!faceSide.empty()) n.push_back("faceSide");
  if (!faceColor.empty()) n.push_back("faceColor");
  if (!vertexColor.empty()) n.push_back("vertexColor");
  if (!vertexHeight.empty()) n.push_back("vertexHeight");
  if (!vertexPiece.empty()) n.push_back("vertexPiece");
  if (!vertexSide.empty()) n.push_back("vertexSide");
  return n;
}

std::vector<std::uint32_t> weldExactDuplicates(const std::vector<std::array<double, 3>>& points,
                                               const std::vector<std::int32_t>* labels) {
  TRUESEAMS_ASSERT(!labels || labels->size() == points.size(), "one label per point");
  const std::size_t n = points.size();
  std::vector<std::uint32_t> canon(n);
  std::size_t cap = 16;
  while (cap < 2 * n) cap <<= 1;
  std::vector<std::uint32_t> table(cap, UINT32_MAX);
  auto bitsOf = [](double d) {
    d += 0.0;  // -0.0 and 0.0 are the same point
    std::uint64_t b;
    std::memcpy(&b, &d, 8);
    return b;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto& q = points[i];
    std::uint64_t h = bitsOf(q[0]) * 0x9E3779B97F4A7C15ull;
    h ^= bitsOf(q[1]) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
    h ^= bitsOf(q[2]) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    if (labels) h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>((*labels)[i])) * 0xD6E8FEB86659FD93ull;
    h ^= h >> 29;
    std::size_t slot = static_cast<std::size_t>(h) & (cap - 1);
    for (;;) {
      const std::uint32_t t = table[slot];
      if (t == UINT32_MAX) {
        table[slot] = static_cast<std::uint32_t>(i);
        canon[i] = static_cast<std::uint32_t>(i);
        break;
      }
      const auto& r = points[t];
      if (r[0] == q[0] && r[1] == q[1] && r[2] == q[2] && (!labels || (*labels)[t] == (*labels)[i])) {
        canon[i] = t;
        break;
      }
      slot = (slot + 1) & (cap - 1);
    }
  }
  return canon;
}

Status parseTriangleSoup(const std::string& name, const std::string& extension, const std::string& bytes,
                         TriangleSoup& out) {
  try {
    TriangleSoup soup;
    const std::string ext = lower(extension);
    if (ext == "ply") parsePly(name, bytes, soup);
    else if (ext == "obj") parseObj(name, bytes, soup);
    else if (ext == "stl") parseStl(name, bytes, soup);
    else
      throw InputError(name, "", "unknown mesh extension '" + extension + "', expected .ply, .obj or .stl");
    if (soup.points.size() >= UINT32_MAX) throw InputError(name, "", "more than 2^32-1 vertices");
    out = std::move(soup);
    return Status::success();
  } catch (const InputError& e) {
    return Status::fromInputError(e);
  }
}

Status readTriangleSoup(const std::string& path, TriangleSoup& out) {
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return Status::failure(ExitCode::BadInput, formatLocated(path, "", "cannot open the file for reading"));
    const std::streamsize size = in.tellg();
    in.seekg(0);
    bytes.resize(static_cast<std::size_t>(size));
    if (size > 0 && !in.read(bytes.data(), size))
      return Status::failure(ExitCode::BadInput, formatLocated(path, "", "cannot read the file"));
  }
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  const std::string ext = (dot == std::string::npos || (slash != std::string::npos && dot < slash)) ? "" : path.substr(dot + 1);
  return parseTriangleSoup(path, ext, bytes, out);
}

}  // namespace trueseams::validate
