#include "trueseams/stitch/thread_output.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>

namespace trueseams {
namespace stitch {
namespace {

std::string hex(const Color& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%02x%02x%02x", int(std::lround(std::clamp(c[0], 0.0, 1.0) * 255)),
                int(std::lround(std::clamp(c[1], 0.0, 1.0) * 255)), int(std::lround(std::clamp(c[2], 0.0, 1.0) * 255)));
  return buf;
}

void number(std::string& s, double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 5);
  if (r.ec != std::errc()) r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

std::string groupName(const std::string& op, int row, const std::string& thread) {
  std::string g = op + "/row" + std::to_string(row) + "/" + thread;
  for (char& c : g)
    if (c == ' ' || c == '\t') c = '_';
  return g;
}

template <class T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

}  // namespace

std::vector<std::vector<Vec3d>> threadWorldPoints(const StitchResult& result, const std::vector<FabricMesh>& fabric,
                                                  const std::vector<int>& nodeOffset, const std::vector<Vec3d>& positions) {
  std::vector<std::vector<Vec3d>> out;
  out.reserve(result.threads.size());
  for (const auto& t : result.threads) {
    std::vector<Vec3d> w;
    w.reserve(t.points.size());
    for (const auto& p : t.points) w.push_back(evaluateAnchor(p.anchor, fabric, nodeOffset, positions));
    out.push_back(std::move(w));
  }
  return out;
}

std::string threadsObj(const StitchResult& result, const std::vector<std::vector<Vec3d>>& world,
                       const std::vector<std::string>& operationNames, const std::string& mtlName) {
  std::string s =
      "# TrueSeams threads (paper §8), world positions in millimetres. One group per operation, needle row and\n"
      "# thread; 'p' names the thread's stitch nodes (where it crosses fabric layers); colours in " + mtlName + ".\n"
      "mtllib " + mtlName + "\n";
  size_t base = 1;
  for (size_t k = 0; k < result.threads.size(); ++k) {
    const Thread& t = result.threads[k];
    s += "g " + groupName(operationNames.at(t.operation), t.row, t.name) + "\n";
    s += "usemtl thread_" + hex(t.colour) + "\n";
    for (const auto& p : world[k]) {
      s += "v ";
      number(s, p[0]);
      s += ' ';
      number(s, p[1]);
      s += ' ';
      number(s, p[2]);
      s += '\n';
    }
    s += 'l';
    for (size_t i = 0; i < world[k].size(); ++i) s += ' ' + std::to_string(base + i);
    s += '\n';
    std::string p;
    for (size_t i = 0; i < t.points.size(); ++i)
      if (t.points[i].kind == ThreadPointKind::Puncture) p += ' ' + std::to_string(base + i);
    if (!p.empty()) s += "p" + p + "\n";
    base += world[k].size();
  }
  return s;
}

std::string threadsMtl(const StitchResult& result) {
  std::set<std::string> seen;
  std::string s = "# TrueSeams thread colours (sRGB), one material per colour\n";
  for (const auto& t : result.threads) {
    const std::string h = hex(t.colour);
    if (!seen.insert(h).second) continue;
    char buf[128];
    std::snprintf(buf, sizeof buf, "newmtl thread_%s\nKd %.4f %.4f %.4f\n", h.c_str(), t.colour[0], t.colour[1], t.colour[2]);
    s += buf;
  }
  return s;
}

std::string threadTubesPly(const StitchResult& result, const std::vector<std::vector<Vec3d>>& world, int sides) {
  sides = std::max(3, sides);
  std::vector<float> verts;                  // x y z
  std::vector<std::array<std::uint8_t, 3>> colours;
  std::vector<std::array<std::int32_t, 3>> faces;
  for (size_t k = 0; k < result.threads.size(); ++k) {
    const auto& pts = world[k];
    // Drop repeated points: a tube needs a direction at every ring.
    std::vector<Vec3d> p;
    for (const auto& q : pts)
      if (p.empty() || (q - p.back()).norm() > 1e-9) p.push_back(q);
    if (p.size() < 2) continue;
    const double r = 0.5 * result.threads[k].thickness;
    const Color& c = result.threads[k].colour;
    const std::array<std::uint8_t, 3> rgb{{std::uint8_t(std::lround(std::clamp(c[0], 0.0, 1.0) * 255)),
                                            std::uint8_t(std::lround(std::clamp(c[1], 0.0, 1.0) * 255)),
                                            std::uint8_t(std::lround(std::clamp(c[2], 0.0, 1.0) * 255))}};
    const int first = static_cast<int>(verts.size() / 3);
    // Parallel transport of a normal along the polyline.
    Vec3d tan0 = (p[1] - p[0]).normalized();
    Vec3d nrm = std::abs(tan0[2]) < 0.9 ? tan0 % Vec3d(0, 0, 1) : tan0 % Vec3d(1, 0, 0);
    nrm.normalize();
    for (size_t i = 0; i < p.size(); ++i) {
      Vec3d tan = i == 0 ? p[1] - p[0] : i + 1 == p.size() ? p[i] - p[i - 1] : (p[i + 1] - p[i]).normalized() + (p[i] - p[i - 1]).normalized();
      if (tan.norm() < 1e-12) tan = p[i] - p[i - 1];
      tan.normalize();
      nrm = nrm - (nrm | tan) * tan;
      if (nrm.norm() < 1e-9) nrm = std::abs(tan[2]) < 0.9 ? tan % Vec3d(0, 0, 1) : tan % Vec3d(1, 0, 0);
      nrm.normalize();
      const Vec3d bin = tan % nrm;
      for (int j = 0; j < sides; ++j) {
        const double a = 2 * M_PI * j / sides;
        const Vec3d q = p[i] + r * (std::cos(a) * nrm + std::sin(a) * bin);
        verts.insert(verts.end(), {float(q[0]), float(q[1]), float(q[2])});
        colours.push_back(rgb);
      }
    }
    const int rings = static_cast<int>(p.size());
    for (int i = 0; i + 1 < rings; ++i)
      for (int j = 0; j < sides; ++j) {
        const int a = first + i * sides + j, b = first + i * sides + (j + 1) % sides;
        const int c2 = a + sides, d2 = b + sides;
        faces.push_back({a, b, d2});
        faces.push_back({a, d2, c2});
      }
    // Caps: a fan from each end ring's first vertex.
    for (int j = 1; j + 1 < sides; ++j) {
      faces.push_back({first, first + j + 1, first + j});
      const int e = first + (rings - 1) * sides;
      faces.push_back({e, e + j, e + j + 1});
    }
  }
  std::string s = "ply\nformat binary_little_endian 1.0\ncomment TrueSeams thread tubes, units mm\nelement vertex " +
                  std::to_string(colours.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
                  "property uchar blue\nelement face " + std::to_string(faces.size()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t v = 0; v < colours.size(); ++v) {
    put(s, verts[3 * v]);
    put(s, verts[3 * v + 1]);
    put(s, verts[3 * v + 2]);
    for (auto c : colours[v]) put(s, c);
  }
  for (const auto& f : faces) {
    put(s, std::uint8_t(3));
    for (auto i : f) put(s, i);
  }
  return s;
}

}  // namespace stitch
}  // namespace trueseams
