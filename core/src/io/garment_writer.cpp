#include "trueseams/io/garment_writer.h"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <unordered_map>

#include "trueseams/util/atomic_file.h"

namespace trueseams::io {
namespace {

void appendNumber(std::string& s, double x) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  s.append(buf, r.ptr);
}

void appendInt(std::string& s, long long x) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  s.append(buf, r.ptr);
}

const char* unitWord(Unit u) {
  switch (u) {
    case Unit::Millimetre: return "millimeters";
    case Unit::Centimetre: return "centimeters";
    case Unit::Metre: return "meters";
  }
  return "millimeters";
}

// One output vertex per world id (vertices without one get their own), in order of first
// appearance over pieces and their vertices.
struct WeldedIndex {
  std::vector<std::vector<int>> index;  // [piece][vertex] -> output vertex
  std::vector<Vec3d> points;            // mm
};

WeldedIndex weld(const Garment& g) {
  WeldedIndex w;
  std::unordered_map<int, int> byWorld;
  w.index.resize(g.pieces.size());
  for (size_t p = 0; p < g.pieces.size(); ++p) {
    const Piece& pc = g.pieces[p];
    w.index[p].resize(pc.mesh.n_vertices());
    for (auto v : pc.mesh.vertices()) {
      const int id = pc.worldId(v);
      int out = -1;
      if (id >= 0) {
        auto it = byWorld.find(id);
        if (it != byWorld.end()) out = it->second;
      }
      if (out < 0) {
        out = static_cast<int>(w.points.size());
        w.points.push_back(pc.mesh.point(v));
        if (id >= 0) byWorld.emplace(id, out);
      }
      w.index[p][v.idx()] = out;
    }
  }
  return w;
}

template <class T>
void appendBinary(std::string& s, T x) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));  // little-endian hosts only (x86-64, arm64)
  s.append(b, sizeof(T));
}

}  // namespace

Status writeGarmentObj(const Garment& g, const std::string& path, GarmentLayout layout, Unit unit) {
  const double inv = 1.0 / millimetresPer(unit);
  std::string s;
  s += "# Written by TrueSeams\n# This file uses ";
  s += unitWord(unit);
  s += " as units for non-parametric coordinates.\n";
  auto vline = [&](const Vec3d& p) {
    s += "v ";
    appendNumber(s, p[0] * inv); s += ' ';
    appendNumber(s, p[1] * inv); s += ' ';
    appendNumber(s, p[2] * inv); s += '\n';
  };
  auto vtline = [&](const Vec2d& p) {
    s += "vt ";
    appendNumber(s, p[0] * inv); s += ' ';
    appendNumber(s, p[1] * inv); s += '\n';
  };
  if (layout == GarmentLayout::Pieces) {
    long long base = 0;
    for (const Piece& pc : g.pieces) {
      s += "g " + pc.name + "\n";
      for (auto v : pc.mesh.vertices()) vline(pc.mesh.point(v));
      for (auto v : pc.mesh.vertices()) vtline(pc.pattern(v));
      for (auto f : pc.mesh.faces()) {
        s += 'f';
        for (auto v : pc.mesh.fv_range(f)) {
          s += ' ';
          appendInt(s, base + v.idx() + 1);
          s += '/';
          appendInt(s, base + v.idx() + 1);
        }
        s += '\n';
      }
      base += static_cast<long long>(pc.mesh.n_vertices());
    }
  } else {
    const WeldedIndex w = weld(g);
    for (const Vec3d& p : w.points) vline(p);
    for (const Piece& pc : g.pieces)
      for (auto v : pc.mesh.vertices()) vtline(pc.pattern(v));
    long long vtBase = 0;
    for (size_t p = 0; p < g.pieces.size(); ++p) {
      const Piece& pc = g.pieces[p];
      s += "g " + pc.name + "\n";
      for (auto f : pc.mesh.faces()) {
        s += 'f';
        for (auto v : pc.mesh.fv_range(f)) {
          s += ' ';
          appendInt(s, w.index[p][v.idx()] + 1);
          s += '/';
          appendInt(s, vtBase + v.idx() + 1);
        }
        s += '\n';
      }
      vtBase += static_cast<long long>(pc.mesh.n_vertices());
    }
  }
  return writeFileAtomic(path, s);
}

Status writeGarmentPly(const Garment& g, const std::string& path, const PlyWriteOptions& opt) {
  const WeldedIndex w = weld(g);
  size_t nFaces = 0;
  for (const Piece& pc : g.pieces) nFaces += pc.mesh.n_faces();
  const char* real = opt.doublePrecision ? "double" : "float";
  std::string s;
  s += "ply\nformat ";
  s += opt.binary ? "binary_little_endian" : "ascii";
  s += " 1.0\ncomment Written by TrueSeams\ncomment units mm\n";
  for (size_t p = 0; p < g.pieces.size(); ++p)
    s += "comment trueseams piece " + std::to_string(p) + " " + g.pieces[p].name + "\n";
  s += "element vertex " + std::to_string(w.points.size()) + "\n";
  s += std::string("property ") + real + " x\nproperty " + real + " y\nproperty " + real + " z\n";
  s += "element face " + std::to_string(nFaces) + "\n";
  s += "property list uchar int vertex_indices\n";
  s += std::string("property list uchar ") + real + " texcoord\n";
  s += "property int piece\nend_header\n";
  auto real1 = [&](double x) {
    if (opt.doublePrecision) appendBinary<double>(s, x);
    else appendBinary<float>(s, static_cast<float>(x));
  };
  if (opt.binary) {
    for (const Vec3d& p : w.points) { real1(p[0]); real1(p[1]); real1(p[2]); }
    for (size_t p = 0; p < g.pieces.size(); ++p) {
      const Piece& pc = g.pieces[p];
      for (auto f : pc.mesh.faces()) {
        s += static_cast<char>(3);
        for (auto v : pc.mesh.fv_range(f)) appendBinary<int32_t>(s, w.index[p][v.idx()]);
        s += static_cast<char>(6);
        for (auto v : pc.mesh.fv_range(f)) { real1(pc.pattern(v)[0]); real1(pc.pattern(v)[1]); }
        appendBinary<int32_t>(s, static_cast<int32_t>(p));
      }
    }
  } else {
    auto num = [&](double x) {
      if (opt.doublePrecision) appendNumber(s, x);
      else appendNumber(s, static_cast<double>(static_cast<float>(x)));
    };
    for (const Vec3d& p : w.points) {
      num(p[0]); s += ' '; num(p[1]); s += ' '; num(p[2]); s += '\n';
    }
    for (size_t p = 0; p < g.pieces.size(); ++p) {
      const Piece& pc = g.pieces[p];
      for (auto f : pc.mesh.faces()) {
        s += '3';
        for (auto v : pc.mesh.fv_range(f)) { s += ' '; appendInt(s, w.index[p][v.idx()]); }
        s += " 6";
        for (auto v : pc.mesh.fv_range(f)) { s += ' '; num(pc.pattern(v)[0]); s += ' '; num(pc.pattern(v)[1]); }
        s += ' ';
        appendInt(s, static_cast<long long>(p));
        s += '\n';
      }
    }
  }
  return writeFileAtomic(path, s);
}

}  // namespace trueseams::io
