#include "trueseams/io/ply_reader.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "trueseams/io/obj_reader.h"  // unitFromComment
#include "trueseams/util/atomic_file.h"
#include "trueseams/util/error.h"

namespace trueseams::io {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parseType(std::string_view s, Type& t) {
  if (s == "char" || s == "int8") t = Type::Int8;
  else if (s == "uchar" || s == "uint8") t = Type::UInt8;
  else if (s == "short" || s == "int16") t = Type::Int16;
  else if (s == "ushort" || s == "uint16") t = Type::UInt16;
  else if (s == "int" || s == "int32") t = Type::Int32;
  else if (s == "uint" || s == "uint32") t = Type::UInt32;
  else if (s == "float" || s == "float32") t = Type::Float32;
  else if (s == "double" || s == "float64") t = Type::Float64;
  else return false;
  return true;
}

size_t typeSize(Type t) {
  switch (t) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 1;
}

bool isFloatType(Type t) { return t == Type::Float32 || t == Type::Float64; }

// An integer-valued double for messages, without casting values no integer type holds.
std::string numText(double x) {
  if (std::abs(x) < 9e15) return std::to_string(static_cast<long long>(x));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// What the reader does with a property's values.
enum class Role {
  Skip, X, Y, Z, U, V, VertexPiece, VertexQuality, Indices, WedgeUv, FacePiece, FaceQuality
};

struct Property {
  std::string name;
  Type type = Type::Float32;
  bool isList = false;
  Type countType = Type::UInt8;
  Role role = Role::Skip;
};

struct Element {
  std::string name;
  unsigned long long count = 0;
  int headerLine = 0;
  std::vector<Property> props;
};

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

std::string_view nextToken(std::string_view& s) {
  size_t i = 0;
  while (i < s.size() && isSpace(s[i])) ++i;
  size_t j = i;
  while (j < s.size() && !isSpace(s[j])) ++j;
  std::string_view tok = s.substr(i, j - i);
  s.remove_prefix(j);
  return tok;
}

// Reads ascii body values; tracks the line for messages.
class AsciiReader {
 public:
  AsciiReader(const std::string& file, std::string_view body, int firstLine)
      : file_(file), p_(body.data()), end_(body.data() + body.size()), line_(firstLine) {}

  [[noreturn]] void fail(const std::string& msg) const {
    throw InputError(file_, "line " + std::to_string(line_), msg);
  }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  // Minimum bytes one value occupies (a digit and a separator, the last one maybe none).
  static size_t minValueBytes(Type) { return 1; }
  void setContext(const Element*, unsigned long long) {}

  double value(Type t) {
    while (p_ < end_ && isSpace(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
    if (p_ == end_) fail("file ends early: expected more values (short body)");
    const char* b = p_;
    while (p_ < end_ && !isSpace(*p_)) ++p_;
    const char* s = b;
    if (*s == '+' && p_ - s > 1) ++s;
    double x = 0;
    auto r = std::from_chars(s, p_, x);
    if (r.ec != std::errc() || r.ptr != p_)
      fail("expected a number, found '" + std::string(b, std::min<size_t>(p_ - b, 40)) + "'");
    if (!isFloatType(t) && x != std::floor(x))
      fail("expected an integer, found '" + std::string(b, std::min<size_t>(p_ - b, 40)) + "'");
    return x;
  }
  void skipRest() {}

 private:
  const std::string& file_;
  const char* p_;
  const char* end_;
  int line_;
};

class BinaryReader {
 public:
  BinaryReader(const std::string& file, std::string_view body, bool bigEndian)
      : file_(file), begin_(reinterpret_cast<const unsigned char*>(body.data())),
        p_(begin_), end_(begin_ + body.size()), swap_(bigEndian) {}

  [[noreturn]] void fail(const std::string& msg) const {
    std::string where = element_ ? "element '" + element_->name + "' " + std::to_string(index_) : "body";
    throw InputError(file_, where, msg);
  }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  static size_t minValueBytes(Type t) { return typeSize(t); }
  void setContext(const Element* e, unsigned long long i) { element_ = e; index_ = i; }

  double value(Type t) {
    const size_t n = typeSize(t);
    if (remaining() < n) fail("file ends inside this element (short body)");
    unsigned char b[8];
    std::memcpy(b, p_, n);
    p_ += n;
    if (swap_) for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
      case Type::Int8: { int8_t v; std::memcpy(&v, b, 1); return v; }
      case Type::UInt8: return b[0];
      case Type::Int16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::UInt16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::Int32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::UInt32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::Float32: { float v; std::memcpy(&v, b, 4); return v; }
      case Type::Float64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

 private:
  const std::string& file_;
  const unsigned char* begin_;
  const unsigned char* p_;
  const unsigned char* end_;
  bool swap_;
  const Element* element_ = nullptr;
  unsigned long long index_ = 0;
};

struct Header {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<Element> elements;
  size_t bodyOffset = 0;
  int bodyLine = 1;  // line the ascii body starts on
};

Header parseHeader(std::string_view bytes, const std::string& file, PlyData& d) {
  Header h;
  auto fail = [&](int line, const std::string& msg) -> void {
    throw InputError(file, "line " + std::to_string(line), msg);
  };
  size_t pos = 0;
  int line = 0;
  bool sawFormat = false, ended = false;
  while (pos < bytes.size()) {
    size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    std::string_view l = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++line;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    std::string_view rest = l;
    const std::string_view key = nextToken(rest);
    if (line == 1) {
      if (key != "ply" || !nextToken(rest).empty()) fail(1, "not a PLY file: the first line must be 'ply'");
      continue;
    }
    if (key.empty()) continue;
    if (key == "format") {
      const std::string_view f = nextToken(rest), v = nextToken(rest);
      if (f == "ascii") h.format = PlyFormat::Ascii;
      else if (f == "binary_little_endian") h.format = PlyFormat::BinaryLittleEndian;
      else if (f == "binary_big_endian") h.format = PlyFormat::BinaryBigEndian;
      else fail(line, "unknown format '" + std::string(f.substr(0, 40)) + "', expected ascii, binary_little_endian or binary_big_endian");
      if (v != "1.0") fail(line, "unsupported PLY version '" + std::string(v.substr(0, 20)) + "', expected 1.0");
      sawFormat = true;
    } else if (key == "comment" || key == "obj_info") {
      std::string_view c = rest;
      std::string_view cr = c;
      if (nextToken(cr) == "trueseams" && nextToken(cr) == "piece") {
        std::string_view lab = nextToken(cr);
        int label = 0;
        auto r = std::from_chars(lab.data(), lab.data() + lab.size(), label);
        while (!cr.empty() && isSpace(cr.front())) cr.remove_prefix(1);
        if (r.ec == std::errc() && r.ptr == lab.data() + lab.size() && !cr.empty())
          d.pieceNames[label] = std::string(cr);
      } else if (!d.unit) {
        d.unit = unitFromComment(c);
      }
    } else if (key == "element") {
      Element e;
      e.name = std::string(nextToken(rest));
      const std::string_view cs = nextToken(rest);
      auto r = std::from_chars(cs.data(), cs.data() + cs.size(), e.count);
      if (e.name.empty() || cs.empty() || r.ec != std::errc() || r.ptr != cs.data() + cs.size())
        fail(line, "expected 'element <name> <count>'");
      e.headerLine = line;
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) fail(line, "property before any element");
      Property p;
      const std::string_view t = nextToken(rest);
      if (t == "list") {
        p.isList = true;
        const std::string_view ct = nextToken(rest), it = nextToken(rest);
        if (!parseType(ct, p.countType) || isFloatType(p.countType))
          fail(line, "list count type '" + std::string(ct.substr(0, 20)) + "' is not an integer type");
        if (!parseType(it, p.type)) fail(line, "unknown property type '" + std::string(it.substr(0, 20)) + "'");
      } else if (!parseType(t, p.type)) {
        fail(line, "unknown property type '" + std::string(t.substr(0, 20)) + "'");
      }
      p.name = std::string(nextToken(rest));
      if (p.name.empty()) fail(line, "property without a name");
      h.elements.back().props.push_back(std::move(p));
    } else if (key == "end_header") {
      ended = true;
      break;
    } else {
      fail(line, "unexpected header line '" + std::string(l.substr(0, 40)) + "'");
    }
  }
  if (line == 0) throw InputError(file, "", "empty file, expected a PLY header");
  if (!ended) fail(line, "header has no 'end_header' (truncated file?)");
  if (!sawFormat) fail(line, "header has no 'format' line");
  h.bodyOffset = std::min(pos, bytes.size());
  h.bodyLine = line + 1;
  return h;
}

// Gives each property of the vertex and face elements its role.
void assignRoles(Header& h, const std::string& file) {
  for (Element& e : h.elements) {
    auto find = [&](const char* n) -> Property* {
      for (Property& p : e.props) if (p.name == n) return &p;
      return nullptr;
    };
    auto scalar = [&](Property* p, Role r) {
      if (!p) return false;
      if (p->isList)
        throw InputError(file, "line " + std::to_string(e.headerLine), "property '" + p->name + "' of element '" + e.name + "' must not be a list");
      p->role = r;
      return true;
    };
    if (e.name == "vertex") {
      if (!find("x") || !find("y") || !find("z"))
        throw InputError(file, "line " + std::to_string(e.headerLine), "element 'vertex' needs properties x, y and z");
      scalar(find("x"), Role::X);
      scalar(find("y"), Role::Y);
      scalar(find("z"), Role::Z);
      const char* uv[][2] = {{"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
      for (auto& pair : uv) {
        Property* pu = find(pair[0]);
        Property* pv = find(pair[1]);
        if (pu && pv) { scalar(pu, Role::U); scalar(pv, Role::V); break; }
      }
      if (!scalar(find("piece"), Role::VertexPiece)) scalar(find("quality"), Role::VertexQuality);
    } else if (e.name == "face") {
      Property* idx = find("vertex_indices");
      if (!idx) idx = find("vertex_index");
      if (!idx || !idx->isList || isFloatType(idx->type))
        throw InputError(file, "line " + std::to_string(e.headerLine), "element 'face' needs an integer list property vertex_indices");
      idx->role = Role::Indices;
      if (Property* tc = find("texcoord")) {
        if (!tc->isList) throw InputError(file, "line " + std::to_string(e.headerLine), "face property 'texcoord' must be a list");
        tc->role = Role::WedgeUv;
      }
      if (!scalar(find("piece"), Role::FacePiece)) scalar(find("quality"), Role::FaceQuality);
    }
  }
}

template <class R>
void readBody(R& r, Header& h, const std::string& file, PlyData& d) {
  std::vector<double> indices, wedge;
  std::vector<double> vertexQuality, faceQuality;
  bool haveVertex = false, haveFace = false;
  for (Element& e : h.elements) {
    if (e.props.empty()) continue;  // holds no bytes at all, however many it declares
    // Guard against absurd counts before allocating: every element needs at least the
    // bytes of its scalars and list counts.
    size_t minBytes = 0;
    for (const Property& p : e.props) minBytes += R::minValueBytes(p.isList ? p.countType : p.type);
    if (e.count > r.remaining() / minBytes)
      throw InputError(file, "line " + std::to_string(e.headerLine),
                       "header declares " + std::to_string(e.count) + " '" + e.name +
                           "' elements, more than the " + std::to_string(r.remaining()) +
                           " bytes left in the file can hold");
    const bool isVertex = e.name == "vertex" && !haveVertex;
    const bool isFace = e.name == "face" && !haveFace;
    if (isVertex) {
      haveVertex = true;
      d.positions.assign(e.count, Vec3d(0, 0, 0));
      bool uv = false, vp = false, vq = false;
      for (const Property& p : e.props) {
        uv |= p.role == Role::U;
        vp |= p.role == Role::VertexPiece;
        vq |= p.role == Role::VertexQuality;
      }
      if (uv) d.vertexTexcoords.assign(e.count, Vec2d(0, 0));
      if (vp) d.vertexPiece.assign(e.count, 0);
      if (vq) vertexQuality.assign(e.count, 0);
    }
    bool faceHasWedge = false, faceHasPiece = false, faceHasQuality = false;
    if (isFace) {
      haveFace = true;
      d.triangles.reserve(e.count);
      d.faceIndex.reserve(e.count);
      for (const Property& p : e.props) {
        faceHasWedge |= p.role == Role::WedgeUv;
        faceHasPiece |= p.role == Role::FacePiece;
        faceHasQuality |= p.role == Role::FaceQuality;
      }
    }
    for (unsigned long long i = 0; i < e.count; ++i) {
      r.setContext(&e, i);
      indices.clear();
      wedge.clear();
      double piece = 0;
      for (const Property& p : e.props) {
        if (p.isList) {
          const double c = r.value(p.countType);
          if (c < 0) r.fail("negative list length " + numText(c) + " for '" + p.name + "'");
          if (c > static_cast<double>(r.remaining() / R::minValueBytes(p.type)))
            r.fail("list '" + p.name + "' of " + numText(c) + " values runs past the end of the file");
          const size_t n = static_cast<size_t>(c);
          const bool keep = (isFace && (p.role == Role::Indices || p.role == Role::WedgeUv));
          std::vector<double>& dst = p.role == Role::Indices ? indices : wedge;
          for (size_t k = 0; k < n; ++k) {
            const double x = r.value(p.type);
            if (keep) dst.push_back(x);
          }
          continue;
        }
        const double x = r.value(p.type);
        if (!isVertex && !isFace) continue;
        switch (p.role) {
          case Role::X: d.positions[i][0] = x; break;
          case Role::Y: d.positions[i][1] = x; break;
          case Role::Z: d.positions[i][2] = x; break;
          case Role::U: if (isVertex) d.vertexTexcoords[i][0] = x; break;
          case Role::V: if (isVertex) d.vertexTexcoords[i][1] = x; break;
          case Role::VertexPiece:
          case Role::VertexQuality:
          case Role::FacePiece:
          case Role::FaceQuality:
            if (!std::isfinite(x) || std::abs(x) > 1e9) r.fail("'" + p.name + "' value is not a usable piece label");
            if (p.role == Role::VertexPiece) d.vertexPiece[i] = static_cast<int>(std::lround(x));
            else if (p.role == Role::VertexQuality) vertexQuality[i] = x;
            else piece = x;
            break;
          default: break;
        }
        if (isVertex && (p.role == Role::X || p.role == Role::Y || p.role == Role::Z || p.role == Role::U || p.role == Role::V) &&
            !std::isfinite(x))
          r.fail("vertex coordinate '" + p.name + "' is not finite");
      }
      if (isFace) {
        const size_t n = indices.size();
        if (n < 3) r.fail("face with " + std::to_string(n) + " vertices, expected at least 3");
        if (faceHasWedge && wedge.size() != 2 * n)
          r.fail("face has " + std::to_string(wedge.size()) + " texcoord values for " + std::to_string(n) + " corners, expected " + std::to_string(2 * n));
        for (size_t k = 0; k < wedge.size(); ++k)
          if (!std::isfinite(wedge[k])) r.fail("texcoord value is not finite");
        for (size_t k = 0; k < n; ++k)
          if (indices[k] < 0 || indices[k] >= static_cast<double>(d.positions.size()) || !haveVertex)
            r.fail("vertex index " + numText(indices[k]) + " out of range (" +
                   std::to_string(d.positions.size()) + " vertices)");
        for (size_t k = 1; k + 1 < n; ++k) {
          d.triangles.push_back({static_cast<int>(indices[0]), static_cast<int>(indices[k]), static_cast<int>(indices[k + 1])});
          d.faceIndex.push_back(static_cast<int>(i));
          if (faceHasWedge)
            d.wedgeTexcoords.push_back({Vec2d(wedge[0], wedge[1]), Vec2d(wedge[2 * k], wedge[2 * k + 1]),
                                        Vec2d(wedge[2 * k + 2], wedge[2 * k + 3])});
          if (faceHasPiece) d.facePiece.push_back(static_cast<int>(std::lround(piece)));
          if (faceHasQuality) faceQuality.push_back(piece);
        }
      }
    }
    if (isFace && !haveVertex)
      throw InputError(file, "line " + std::to_string(e.headerLine), "element 'face' comes before element 'vertex'");
  }
  // `quality` is a label only when every value is an integer; otherwise it is some other
  // scalar (MeshLab writes curvature or distance there) and is ignored.
  auto integral = [](const std::vector<double>& q) {
    for (double x : q) if (x != std::floor(x)) return false;
    return true;
  };
  if (!vertexQuality.empty()) {
    if (integral(vertexQuality)) {
      d.vertexPiece.resize(vertexQuality.size());
      for (size_t i = 0; i < vertexQuality.size(); ++i) d.vertexPiece[i] = static_cast<int>(vertexQuality[i]);
    } else {
      d.warnings.push_back(file + ": vertex 'quality' is not integer-valued; not used as a piece label");
    }
  }
  if (!faceQuality.empty()) {
    if (integral(faceQuality)) {
      d.facePiece.resize(faceQuality.size());
      for (size_t i = 0; i < faceQuality.size(); ++i) d.facePiece[i] = static_cast<int>(faceQuality[i]);
    } else {
      d.warnings.push_back(file + ": face 'quality' is not integer-valued; not used as a piece label");
    }
  }
  if (!haveVertex) throw InputError(file, "", "no 'vertex' element in the header");
}

}  // namespace

Status parsePly(std::string_view bytes, const std::string& filename, PlyData& out) {
  try {
    PlyData d;
    Header h = parseHeader(bytes, filename, d);
    assignRoles(h, filename);
    d.format = h.format;
    const std::string_view body = bytes.substr(h.bodyOffset);
    if (h.format == PlyFormat::Ascii) {
      AsciiReader r(filename, body, h.bodyLine);
      readBody(r, h, filename, d);
    } else {
      BinaryReader r(filename, body, h.format == PlyFormat::BinaryBigEndian);
      readBody(r, h, filename, d);
    }
    out = std::move(d);
    return Status::success();
  } catch (const InputError& e) {
    return Status::fromInputError(e);
  }
}

Status readPly(const std::string& path, PlyData& out) {
  std::string bytes;
  Status s = readFileToString(path, bytes);
  if (!s.ok()) return s;
  return parsePly(bytes, path, out);
}

}  // namespace trueseams::io
