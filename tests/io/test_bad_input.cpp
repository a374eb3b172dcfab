// Every class of bad input gives BadInput with a one-line message naming the file and
// the place, never a crash, an abort or a hang.
#include <catch2/catch.hpp>

#include <cstring>

#include "trueseams/io/garment_reader.h"
#include "trueseams/io/garmentcode.h"

using namespace trueseams;
using namespace trueseams::io;

namespace {
void requireBad(const Status& s, const std::string& file, const std::string& where, const std::string& what) {
  INFO(s.message);
  REQUIRE(s.code == ExitCode::BadInput);
  CHECK(s.message.find('\n') == std::string::npos);
  CHECK(s.message.rfind(file + ": ", 0) == 0);
  CHECK(s.message.find(where) != std::string::npos);
  CHECK(s.message.find(what) != std::string::npos);
}
Status readMem(const std::string& text, const std::string& name) { return readGarmentFromMemory(text, name).status; }

const char* kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";
const std::string kPlyHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "property float s\nproperty float t\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
}  // namespace

TEST_CASE("bad OBJ input: truncated, wrong types, out of range, empty, NaN", "[io]") {
  requireBad(readMem(std::string(kTri) + "f 1/1 2/2\n", "a.obj"), "a.obj", "line 7", "at least 3");
  requireBad(readMem("v 0 0\n", "b.obj"), "b.obj", "line 1", "expected z");                      // truncated line
  requireBad(readMem(std::string(kTri) + "f 1/1 2/2 3/", "c.obj"), "c.obj", "line 7", "mixes");  // truncated file ending inside a face
  requireBad(readMem("v 0 zero 0\n", "d.obj"), "d.obj", "line 1", "expected y as a number");      // wrong type
  requireBad(readMem(std::string(kTri) + "f 1/1 2/2 x/3\n", "e.obj"), "e.obj", "line 7", "vertex index");
  requireBad(readMem(std::string(kTri) + "f 1/1 2/2 9/3\n", "f.obj"), "f.obj", "line 7", "index 9 out of range (3");
  requireBad(readMem(std::string(kTri) + "f 1/1 2/2 3/-7\n", "g.obj"), "g.obj", "line 7", "out of range");
  requireBad(readMem(std::string(kTri) + "f 0/1 2/2 3/3\n", "h.obj"), "h.obj", "line 7", "index 0");
  requireBad(readMem("# nothing\n", "i.obj"), "i.obj", "", "empty mesh");
  requireBad(readMem("", "j.obj"), "j.obj", "", "empty mesh");
  requireBad(readMem("v nan 0 0\n", "k.obj"), "k.obj", "line 1", "not finite");
  requireBad(readMem("v 0 0 inf\n", "l.obj"), "l.obj", "line 1", "not finite");
  requireBad(readMem("v 0 0 1e999\n", "m.obj"), "m.obj", "line 1", "");
  requireBad(readMem("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "n.obj"), "n.obj", "line 4", "texture coordinates");
  requireBad(readMem(std::string(kTri) + "f 1/1 2 3/3\n", "o.obj"), "o.obj", "line 7", "mixes");
}

TEST_CASE("bad PLY input: header, short body, counts, indices, NaN", "[io]") {
  requireBad(readMem("plx\n", "a.ply"), "a.ply", "line 1", "not a PLY file");
  requireBad(readMem("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n", "b.ply"), "b.ply", "line", "end_header");
  requireBad(readMem("ply\nformat ascii 2.0\nend_header\n", "c.ply"), "c.ply", "line 2", "version");
  requireBad(readMem("ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\nend_header\n", "d.ply"), "d.ply", "line 4",
             "unknown property type");
  requireBad(readMem("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n", "e.ply"), "e.ply", "line 3",
             "x, y and z");
  requireBad(readMem("ply\nformat ascii 1.0\nbogus line\nend_header\n", "f.ply"), "f.ply", "line 3", "unexpected header line");
  requireBad(readMem(kPlyHead + "0 0 0 0 0\n1 0 0 1 0\n", "g.ply"), "g.ply", "line", "short body");
  requireBad(readMem(kPlyHead + "0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 5\n", "h.ply"), "h.ply", "line 15",
             "vertex index 5 out of range (3 vertices)");
  requireBad(readMem(kPlyHead + "0 0 0 0 0\n1 nan 0 1 0\n0 1 0 0 1\n3 0 1 2\n", "i.ply"), "i.ply", "line 13", "not finite");
  requireBad(readMem(kPlyHead + "0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2.5\n", "j.ply"), "j.ply", "line 15", "integer");
  // A header claiming billions of elements is rejected before any allocation.
  std::string huge = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
                     "property float z\nelement face 4000000000\nproperty list uchar int vertex_indices\nend_header\n";
  huge += std::string(64, '\0');
  requireBad(readMem(huge, "k.ply"), "k.ply", "line 3", "more than the");
  // A binary list whose length runs past the end.
  std::string shortList = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n";
  shortList += std::string(36, '\0');
  const int32_t n = 1 << 30;
  shortList.append(reinterpret_cast<const char*>(&n), 4);
  requireBad(readMem(shortList, "l.ply"), "l.ply", "element 'face' 0", "past the end");
  requireBad(readMem("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "end_header\n0 0 0\n1 0 0\n0 1 0\n", "m.ply"), "m.ply", "", "empty mesh");
  requireBad(readMem(kPlyHead + "0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n2 0 1\n", "n.ply"), "n.ply", "line 15", "at least 3");
  // Valid PLY, but no pattern: the face is named as the PLY parser counts (from 0).
  requireBad(readMem("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "o.ply"),
             "o.ply", "element 'face' 0", "no texture coordinates");
}

TEST_CASE("regressions found by fuzzing: huge coordinates, counts and indices", "[io]") {
  // Unwelded pieces whose bounding box overflows a double: no undefined grid arithmetic.
  const std::string huge = "g a\nv 1e300 0 0\nv -1e300 0 0\nv 0 1e300 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n"
                           "g b\nv 1e-300 0 0\nv 2 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 4/4 5/5 6/6\n";
  requireBad(readMem(huge, "huge.obj"), "huge.obj", "", "too large");
  // In mm, 1e308 cm overflows.
  requireBad(readMem("# units: cm\nv 1e308 0 0\nv 0 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n", "cm.obj"), "cm.obj",
             "line 8", "non-finite");
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  requireBad(readMem(head + "5.55556e+85 0 1 2\n", "count.ply"), "count.ply", "line 13", "runs past the end");
  requireBad(readMem(head + "3 0 1 1e300\n", "index.ply"), "index.ply", "line 13", "vertex index 1e+300 out of range");
  GarmentCodePattern p;
  requireBad(parseGarmentCode(R"({"pattern": {"panels": {"p": {"vertices": [[0,0],[1e307,0],[0,1]], "edges": [{"endpoints": [0,1]}]}}}})",
                              "big.json", p),
             "big.json", "/pattern/panels/p/vertices/1", "too large");
}

TEST_CASE("bad garment files: unknown extension, missing file, directory", "[io]") {
  requireBad(readGarment("/tmp/garment.stl").status, "/tmp/garment.stl", "", "unknown garment file extension '.stl'");
  requireBad(readGarment("/tmp/noext").status, "/tmp/noext", "", "(none)");
  requireBad(readGarment("/nonexistent/folder/x.obj").status, "/nonexistent/folder/x.obj", "", "cannot open");
  GarmentCodePattern p;
  requireBad(readGarmentCode("/nonexistent/x.json", p), "/nonexistent/x.json", "", "cannot open");
}

TEST_CASE("bad GarmentCode JSON names the JSON path", "[io]") {
  auto parse = [](const std::string& text) {
    GarmentCodePattern p;
    p.source = "untouched";
    Status s = parseGarmentCode(text, "p.json", p);
    CHECK(p.source == "untouched");  // a failure leaves the output as it was
    return s;
  };
  const std::string panel = R"("vertices": [[0,0],[1,0],[1,1],[0,1]])";
  requireBad(parse(R"({"pattern": {"panels": {"front": {)" + panel +
                   R"(, "edges": [{"endpoints": [0,1]}, {"endpoints": [1,2]}, {"endpoints": [2,7]}]}}}})"),
             "p.json", "/pattern/panels/front/edges/2/endpoints", "index 7 out of range (4 vertices)");
  requireBad(parse(R"({"pattern": {"panels": {"front": {"vertices": "many", "edges": []}}}})"), "p.json",
             "/pattern/panels/front/vertices", "expected an array, found string");
  requireBad(parse(R"({"pattern": {"panels": {"front": {"vertices": [[0,0],[1,"a"]], "edges": []}}}})"), "p.json",
             "/pattern/panels/front/vertices/1/1", "expected a number");
  requireBad(parse(R"({"pattern": {"panels": {"a/b": {)" + panel + R"(, "edges": [{"endpoints": [0,1], "curvature": [0.5]}]}}}})"),
             "p.json", "/pattern/panels/a~1b/edges/0/curvature", "at least 2");
  requireBad(parse(R"({"pattern": {"panels": {"f": {)" + panel +
                   R"(, "edges": [{"endpoints": [0,1], "curvature": {"type": "circle", "params": [1, 0, 1]}}]}}}})"),
             "p.json", "/pattern/panels/f/edges/0/curvature/type", "unsupported curvature type 'circle'");
  requireBad(parse(R"({"pattern": {"panels": {"f": {)" + panel + R"(, "edges": [{"endpoints": [0,1]}]}},
                       "stitches": [[{"panel": "g", "edge": 0}, {"panel": "f", "edge": 0}]]}})"),
             "p.json", "/pattern/stitches/0/0/panel", "no panel named 'g'");
  requireBad(parse(R"({"pattern": {"panels": {"f": {)" + panel + R"(, "edges": [{"endpoints": [0,1]}]}},
                       "stitches": [[{"panel": "f", "edge": 0}, {"panel": "f", "edge": 3}]]}})"),
             "p.json", "/pattern/stitches/0/1/edge", "edge 3 out of range");
  requireBad(parse(R"({"pattern": {"panels": {}}})"), "p.json", "/pattern/panels", "no panels");
  requireBad(parse(R"({"patern": {}})"), "p.json", "/", "missing member 'pattern'");
  requireBad(parse("{\"pattern\": {\n\"panels\": [1, 2,\n"), "p.json", "line 3", "invalid JSON");
  requireBad(parse(""), "p.json", "line 1", "invalid JSON");
}
