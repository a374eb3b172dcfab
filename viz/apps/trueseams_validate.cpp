// trueseams-validate: proves a triangle mesh (and its thread polylines) free of
// self-intersections with exact predicates, and draws a report a person can look at.
// Exit codes: 0 clean (warnings allowed), 1 intersections found, 2 bad input,
// 3 a report file could not be written, 4 internal error.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#ifdef TRUESEAMS_HAVE_TBB
#include <tbb/global_control.h>
#endif

#include "trueseams/util/error.h"
#include "trueseams/validate/render.h"
#include "trueseams/validate/report.h"
#include "trueseams/validate/thread_set.h"
#include "trueseams/validate/triangle_soup.h"
#include "trueseams/validate/validation.h"

namespace {

using namespace trueseams;
using namespace trueseams::validate;

int fail(ExitCode code, const std::string& message) {
  std::cerr << "trueseams-validate: " << message << "\n";
  return static_cast<int>(code);
}

bool parseSection(const std::string& text, SectionPlane& plane, std::string& error) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(tok, &used));
      if (used != tok.size()) throw std::invalid_argument(tok);
    } catch (const std::exception&) {
      error = "--section " + text + ": '" + tok + "' is not a number; expected X,Y,Z,NX,NY,NZ";
      return false;
    }
  }
  if (v.size() != 6) {
    error = "--section " + text + ": expected 6 comma-separated numbers X,Y,Z,NX,NY,NZ";
    return false;
  }
  if (v[3] == 0 && v[4] == 0 && v[5] == 0) {
    error = "--section " + text + ": the normal NX,NY,NZ must not be zero";
    return false;
  }
  plane.point = {v[0], v[1], v[2]};
  plane.normal = {v[3], v[4], v[5]};
  plane.label = "at --section " + text;
  return true;
}

int run(int argc, char** argv) {
  CLI::App app{"trueseams-validate: exact self-intersection check and visual report for triangle meshes "
               "(OBJ, PLY, STL)"};
  std::string meshPath, threadsPath, reportDir;
  bool json = false, noRender = false, quiet = false, progressFlag = false;
  ValidationOptions opt;
  RenderOptions ropt;
  std::vector<std::string> sections;
  std::vector<std::uint64_t> sectionFaces;
  int jobs = 0;
  app.add_option("MESH", meshPath, "triangle mesh to check (.obj, .ply, .stl)")->required();
  app.add_option("--threads", threadsPath, "thread polylines (OBJ subset: v, l, p = declared punctures; see viz/README.md)");
  app.add_option("--report", reportDir, "write DIR/report.json, DIR/report.html and the PNG pictures");
  app.add_flag("--json", json, "print report.json to stdout instead of the text summary");
  app.add_option("--thickness", opt.thickness, "fabric thickness in mm (default 0.5)");
  app.add_option("--clearance", opt.clearance,
                 "near-contact distance in mm (default 0.5 x thickness; 0 disables the near-contact check)");
  app.add_option("--needle-ratio", opt.needleRatio, "longest / shortest edge above which a face is a needle (default 20)");
  app.add_option("--thread-radius", opt.threadRadius, "thread radius in mm (default 0.1)");
  app.add_option("--puncture-tolerance", opt.punctureTolerance,
                 "a thread may cross fabric this close to a declared puncture, mm (default = thickness)");
  app.add_option("--loose-distance", opt.looseDistance,
                 "a thread point farther than this from all fabric hangs in air, mm (default thickness/2 + 12 x thread radius; 0 disables)");
  app.add_option("--max-offenders", opt.maxOffenders, "worst offenders listed per check (default 20)");
  // One value per occurrence, so that `--section P MESH` does not swallow MESH.
  app.add_option("--section", sections, "cross-section plane X,Y,Z,NX,NY,NZ (point and normal, mm); repeatable")
      ->allow_extra_args(false);
  app.add_option("--section-face", sectionFaces,
                 "cross-section through the centroid of face F, across the nearest boundary edge; repeatable")
      ->allow_extra_args(false);
  app.add_option("--section-radius", ropt.sectionRadius, "half-width of the cross-section plots, mm (default 40 x thickness)");
  app.add_option("--closeups", ropt.closeups, "close-up pictures at the worst spots (default 4)");
  app.add_option("--image-size", ropt.width, "picture width in pixels (height = 3/4 of it; default 960)");
  app.add_flag("--no-render", noRender, "write the report without pictures (no display needed)");
  app.add_option("--jobs", jobs, "worker threads (default: all cores)");
  app.add_flag("--progress", progressFlag, "always print progress lines on stderr (default: only for meshes over 500k faces)");
  app.add_flag("-q,--quiet", quiet, "no text summary on stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : static_cast<int>(ExitCode::BadInput);
  }
  if (!(opt.thickness > 0)) return fail(ExitCode::BadInput, "--thickness must be > 0 mm");
  if (!(opt.needleRatio > 1)) return fail(ExitCode::BadInput, "--needle-ratio must be > 1");
  if (opt.threadRadius < 0) return fail(ExitCode::BadInput, "--thread-radius must be >= 0 mm");
  if (!std::isfinite(opt.looseDistance)) return fail(ExitCode::BadInput, "--loose-distance must be a number of mm");
  if (ropt.width < 64 || ropt.width > 8192) return fail(ExitCode::BadInput, "--image-size must be within 64..8192");
  ropt.height = ropt.width * 3 / 4;
  ropt.thickness = opt.thickness;
  for (const auto& s : sections) {
    SectionPlane p;
    std::string err;
    if (!parseSection(s, p, err)) return fail(ExitCode::BadInput, err);
    ropt.sections.push_back(p);
  }
#ifdef TRUESEAMS_HAVE_TBB
  std::unique_ptr<tbb::global_control> limit;
  if (jobs > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, jobs);
#endif
  opt.parallel = jobs != 1;

  auto t0 = std::chrono::steady_clock::now();
  TriangleSoup mesh;
  Status st = readTriangleSoup(meshPath, mesh);
  if (!st.ok()) return fail(st.code, st.message);
  ThreadSet threads;
  if (!threadsPath.empty()) {
    st = readThreadSet(threadsPath, threads);
    if (!st.ok()) return fail(st.code, st.message);
  }
  const double readSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (auto f : sectionFaces) {
    if (f >= mesh.faces.size())
      return fail(ExitCode::BadInput, "--section-face " + std::to_string(f) + ": the mesh has " +
                                          std::to_string(mesh.faces.size()) + " faces");
    const auto& t = mesh.faces[f];
    std::array<double, 3> c{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) c[d] += mesh.points[t[k]][d] / 3;
    ropt.sections.push_back(sectionAcrossNearestBoundary(mesh, c, "through face " + std::to_string(f)));
  }

  const bool showProgress = progressFlag || mesh.faces.size() >= 500000;
  if (showProgress) {
    std::fprintf(stderr, "trueseams-validate: read %zu faces, %zu vertices in %.2f s\n", mesh.faces.size(),
                 mesh.points.size(), readSeconds);
    auto start = std::chrono::steady_clock::now();
    opt.progress = [start](const char* stage, double fraction) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (fraction > 0 && fraction < 1)
        std::fprintf(stderr, "trueseams-validate: [%6.2f s] %s %3.0f%%\n", s, stage, 100 * fraction);
      else
        std::fprintf(stderr, "trueseams-validate: [%6.2f s] %s\n", s, stage);
    };
  }
  const ValidationResult res = validateMesh(mesh, opt, threadsPath.empty() ? nullptr : &threads);
  if (!res.status.ok()) return fail(res.status.code, formatLocated(meshPath, "", res.status.message));

  ReportInputs in;
  in.meshPath = meshPath;
  in.threadsPath = threadsPath;
  in.mesh = &mesh;
  in.options = &opt;
  in.result = &res;
  in.readSeconds = readSeconds;
  if (!reportDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(reportDir, ec);
    if (ec) return fail(ExitCode::WriteFailed, formatLocated(reportDir, "", "cannot create the report folder: " + ec.message()));
    if (noRender) {
      in.render.status = "skipped";
      in.render.message = "pictures not drawn (--no-render)";
    } else {
      if (showProgress) std::fprintf(stderr, "trueseams-validate: rendering pictures\n");
      if (!threadsPath.empty()) ropt.threads = &threads;
      in.render = renderImages(mesh, res, ropt, reportDir);
      if (in.render.status == "no_display")
        std::cerr << "trueseams-validate: warning: " << in.render.message << "; the report has no pictures\n";
      else if (in.render.status == "failed")
        return fail(ExitCode::WriteFailed, in.render.message);
    }
    st = writeReport(reportDir, in);
    if (!st.ok()) return fail(st.code, st.message);
  }
  if (json) {
    std::cout << reportJson(in).dump(2) << "\n";
  } else if (!quiet) {
    std::cout << meshPath << ": " << res.faces << " faces, " << res.components << " components, " << res.pieces
              << " pieces\n"
              << "  self-intersecting pairs:   " << res.intersectingPairs << " (" << res.intersectingPairsBetweenComponents
              << " between components)\n"
              << "  near-contacts < " << res.clearance << " mm: " << res.nearContactPairs << "\n"
              << "  degenerate faces:          " << res.degenerateFaces << "\n"
              << "  needle faces:              " << res.needleFaces << "\n"
              << "  non-manifold edges:        " << res.nonManifoldEdges << "\n"
              << "  flipped neighbours:        " << res.flippedEdges << "\n";
    if (res.threadsChecked)
      std::cout << "  thread-fabric crossings:   " << res.threadFabricCrossings << " (" << res.threadPuncturesUsed
                << " at declared punctures)\n"
                << "  thread-thread crossings:   " << res.threadThreadCrossings << "\n"
                << "  thread segments in air:    " << res.threadLooseSegments << " (> " << res.looseDistance
                << " mm from fabric)\n";
    if (!res.threadLoose.empty()) {
      const ThreadFinding& w = res.threadLoose[0];
      char line[200];
      if (std::isfinite(w.distance))
        std::snprintf(line, sizeof line, "%.2f mm off at (%.6g, %.6g, %.6g)", w.distance, w.position[0], w.position[1], w.position[2]);
      else
        std::snprintf(line, sizeof line, "no fabric within %.3g mm at (%.6g, %.6g, %.6g)", 2 * res.looseDistance,
                      w.position[0], w.position[1], w.position[2]);
      std::cout << "    farthest: " << line << ", polyline " << w.polyline << (w.name.empty() ? "" : " (" + w.name + ")") << "\n";
    }
    double total = readSeconds;
    for (const auto& t : res.timings) total += t.second;
    std::cout << "  read + check: " << total << " s\n";
    std::cout << (res.hasIntersections() ? "INTERSECTIONS FOUND" : res.hasWarnings() ? "no intersections (warnings)" : "clean")
              << "\n";
    if (!reportDir.empty()) std::cout << "report: " << reportDir << "/report.html\n";
  }
  return static_cast<int>(exitCodeFor(res));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const trueseams::ContractError& e) {
    return fail(trueseams::ExitCode::Internal, std::string("internal error: ") + e.what());
  } catch (const std::bad_alloc&) {
    return fail(trueseams::ExitCode::Internal, "out of memory");
  } catch (const std::exception& e) {
    return fail(trueseams::ExitCode::Internal, std::string("internal error: ") + e.what());
  }
}
