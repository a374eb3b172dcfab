#include "trueseams/util/xml_escape.h"
#include "trueseams/validate/report.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "trueseams/util/atomic_file.h"

namespace trueseams::validate {
namespace {

using nlohmann::json;

json vec3(const std::array<double, 3>& p) { return json::array({p[0], p[1], p[2]}); }

json facePairs(const std::vector<FacePair>& v, bool withDistance) {
  json a = json::array();
  for (const auto& p : v) {
    json o = {{"faces", {p.a, p.b}}, {"pieces", {p.pieceA, p.pieceB}}, {"position", vec3(p.position)}};
    if (withDistance) o["distance_mm"] = p.distance;
    a.push_back(o);
  }
  return a;
}

json faceFindings(const std::vector<FaceFinding>& v, const char* valueKey) {
  json a = json::array();
  for (const auto& f : v)
    a.push_back({{"face", f.face}, {"piece", f.piece}, {"position", vec3(f.position)}, {valueKey, f.value}});
  return a;
}

json edgeFindings(const std::vector<EdgeFinding>& v) {
  json a = json::array();
  for (const auto& e : v)
    a.push_back({{"vertices", {e.v0, e.v1}}, {"faces", e.faces}, {"position", vec3(e.position)}});
  return a;
}

// Which thread check a finding list comes from.
enum class ThreadCheck { Fabric, Thread, Loose };

json threadFindings(const std::vector<ThreadFinding>& v, ThreadCheck check) {
  json a = json::array();
  for (const auto& t : v) {
    json o = {{"polyline", t.polyline}, {"name", t.name}, {"segment", t.segment}, {"position", vec3(t.position)}};
    if (check == ThreadCheck::Fabric) {
      o["face"] = t.face;
      o["piece"] = t.piece;
      o["nearest_puncture_mm"] = std::isfinite(t.distance) ? json(t.distance) : json(nullptr);
    } else if (check == ThreadCheck::Loose) {
      o["nearest_face"] = t.face;
      o["piece"] = t.piece;
      o["distance_to_fabric_mm"] = std::isfinite(t.distance) ? json(t.distance) : json(nullptr);
    } else {
      o["other_polyline"] = t.otherPolyline;
      o["other_segment"] = t.otherSegment;
      o["distance_mm"] = t.distance;
    }
    a.push_back(o);
  }
  return a;
}

std::string fmt(double v, int prec = 4) {
  std::ostringstream s;
  s.precision(prec);
  s << v;
  return s.str();
}

std::string pos(const std::array<double, 3>& p) {
  return "(" + fmt(p[0], 6) + ", " + fmt(p[1], 6) + ", " + fmt(p[2], 6) + ")";
}

}  // namespace

ExitCode exitCodeFor(const ValidationResult& r) { return r.hasIntersections() ? ExitCode::Findings : ExitCode::Ok; }

json reportJson(const ReportInputs& in) {
  const ValidationResult& r = *in.result;
  const ValidationOptions& o = *in.options;
  const TriangleSoup& m = *in.mesh;
  const std::string status = r.hasIntersections() ? "intersections" : (r.hasWarnings() ? "warnings" : "clean");
  json j;
  j["schema"] = "trueseams-validate/1";
  j["input"] = {{"mesh", in.meshPath},
                {"format", m.format},
                {"threads", in.threadsPath.empty() ? json(nullptr) : json(in.threadsPath)},
                {"vertices", r.vertices},
                {"welded_vertices", r.weldedVertices},
                {"faces", r.faces},
                {"components", r.components},
                {"pieces", r.pieces},
                {"attributes", m.attributeNames()},
                {"bbox_min", {r.bboxMin[0], r.bboxMin[1], r.bboxMin[2]}},
                {"bbox_max", {r.bboxMax[0], r.bboxMax[1], r.bboxMax[2]}}};
  j["options"] = {{"thickness_mm", o.thickness},
                  {"clearance_mm", r.clearance},
                  {"needle_ratio", o.needleRatio},
                  {"thread_radius_mm", o.threadRadius},
                  {"puncture_tolerance_mm", r.punctureTolerance},
                  {"loose_distance_mm", r.looseDistance},
                  {"max_offenders", o.maxOffenders}};
  j["summary"] = {{"status", status},
                  {"exit_code", static_cast<int>(exitCodeFor(r))},
                  {"self_intersections", r.intersectingPairs},
                  {"near_contacts", r.nearContactPairs},
                  {"degenerate_faces", r.degenerateFaces},
                  {"needle_faces", r.needleFaces},
                  {"non_manifold_edges", r.nonManifoldEdges},
                  {"flipped_edges", r.flippedEdges},
                  {"boundary_edges", r.boundaryEdges},
                  {"thread_fabric_crossings", r.threadFabricCrossings},
                  {"thread_thread_crossings", r.threadThreadCrossings},
                  {"loose_thread_segments", r.threadLooseSegments}};
  std::size_t intersectingFaces = 0;
  for (auto f : r.faceIntersects) intersectingFaces += f;
  json checks;
  checks["self_intersections"] = {{"count", r.intersectingPairs},
                                  {"between_components", r.intersectingPairsBetweenComponents},
                                  {"faces", intersectingFaces},
                                  {"worst", facePairs(r.intersections, false)}};
  checks["near_contacts"] = {{"count", r.nearContactPairs},
                             {"min_distance_mm", r.nearContactPairs ? json(r.minNearContactDistance) : json(nullptr)},
                             {"worst", facePairs(r.nearContacts, true)}};
  checks["degenerate_faces"] = {{"count", r.degenerateFaces}, {"worst", faceFindings(r.degenerates, "area_mm2")}};
  checks["needle_faces"] = {{"count", r.needleFaces}, {"worst", faceFindings(r.needles, "edge_ratio")}};
  checks["non_manifold_edges"] = {{"count", r.nonManifoldEdges}, {"worst", edgeFindings(r.nonManifold)}};
  checks["flipped_normals"] = {{"count", r.flippedEdges}, {"worst", edgeFindings(r.flipped)}};
  if (r.threadsChecked)
    checks["threads"] = {{"polylines", r.threadPolylines},
                         {"segments", r.threadSegments},
                         {"declared_punctures", r.threadPunctures},
                         {"punctures_used", r.threadPuncturesUsed},
                         {"fabric_crossings", {{"count", r.threadFabricCrossings}, {"worst", threadFindings(r.threadFabric, ThreadCheck::Fabric)}}},
                         {"thread_crossings", {{"count", r.threadThreadCrossings}, {"worst", threadFindings(r.threadThread, ThreadCheck::Thread)}}},
                         {"loose_segments", {{"count", r.threadLooseSegments}, {"worst", threadFindings(r.threadLoose, ThreadCheck::Loose)}}}};
  else
    checks["threads"] = nullptr;
  j["checks"] = checks;
  json t = json::object();
  t["read"] = in.readSeconds;
  double total = in.readSeconds;
  for (const auto& [name, s] : r.timings) t[name] = s, total += s;
  t["render"] = in.render.seconds;
  total += in.render.seconds;
  t["total"] = total;
  j["timings_s"] = t;
  json imgs = json::array();
  for (const auto& im : in.render.images) imgs.push_back({{"file", im.file}, {"caption", im.caption}, {"kind", im.kind}});
  j["render"] = {{"status", in.render.status}, {"message", in.render.message}, {"images", imgs}};
  return j;
}

std::string reportHtml(const ReportInputs& in) {
  const ValidationResult& r = *in.result;
  std::ostringstream h;
  const bool bad = r.hasIntersections();
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>trueseams-validate: "
    << xmlEscape(in.meshPath) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:1.5em;max-width:1400px;color:#222}\n"
    << "table{border-collapse:collapse;margin:0.6em 0 1.4em}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}\n"
    << "th{background:#eee}.ok{background:#d8f5d0}.warn{background:#fff1c2}.err{background:#ffd0d0}\n"
    << "figure{display:inline-block;margin:6px;vertical-align:top}figure img{width:460px;border:1px solid #999}\n"
    << "figcaption{font-size:90%;max-width:460px}code{background:#f3f3f3}\n</style></head><body>\n";
  h << "<h1>trueseams-validate</h1>\n<p>Mesh <code>" << xmlEscape(in.meshPath) << "</code> (" << xmlEscape(in.mesh->format) << ", "
    << r.faces << " faces, " << r.weldedVertices << " distinct vertices, " << r.components << " connected components, "
    << r.pieces << " pieces)";
  if (!in.threadsPath.empty()) h << "; threads <code>" << xmlEscape(in.threadsPath) << "</code>";
  h << ".</p>\n<p style=\"font-size:130%\" class=\"" << (bad ? "err" : r.hasWarnings() ? "warn" : "ok") << "\"><b>"
    << (bad ? "Intersections found" : r.hasWarnings() ? "No intersections; warnings below" : "Clean: no intersections, no warnings")
    << "</b></p>\n";
  auto row = [&](const std::string& name, std::size_t count, bool error, const std::string& note) {
    h << "<tr class=\"" << (count == 0 ? "ok" : error ? "err" : "warn") << "\"><td>" << xmlEscape(name) << "</td><td>" << count
      << "</td><td>" << (count == 0 ? "ok" : error ? "error" : "warning") << "</td><td>" << note << "</td></tr>\n";
  };
  h << "<h2>Summary</h2>\n<table><tr><th>check</th><th>count</th><th>verdict</th><th>notes</th></tr>\n";
  row("triangle-triangle self-intersections (pairs)", r.intersectingPairs, true,
      "exact predicates; " + std::to_string(r.intersectingPairsBetweenComponents) + " between different components");
  row("near-contacts closer than " + fmt(r.clearance) + " mm (pairs)", r.nearContactPairs, false,
      r.nearContactPairs ? "closest " + fmt(r.minNearContactDistance) + " mm" : "");
  row("degenerate faces", r.degenerateFaces, false, "zero area (exact test) or repeated vertex");
  row("needle faces (edge ratio > " + fmt(in.options->needleRatio) + ")", r.needleFaces, false, "");
  row("non-manifold edges", r.nonManifoldEdges, false, "more than two faces on one edge");
  row("inconsistently oriented neighbours (edges)", r.flippedEdges, false, "flipped normals across an edge");
  if (r.threadsChecked) {
    row("threads crossing fabric away from punctures", r.threadFabricCrossings, true,
        std::to_string(r.threadPuncturesUsed) + " crossings at declared punctures (tolerance " + fmt(r.punctureTolerance) + " mm)");
    row("thread segments crossing each other", r.threadThreadCrossings, true,
        "closer than 2 x thread radius = " + fmt(2 * in.options->threadRadius) + " mm");
    row("thread segments in air", r.threadLooseSegments, false,
        "a point farther than " + fmt(r.looseDistance) + " mm from all fabric: the stitch holds no layers there");
  }
  h << "</table>\n<p>" << r.boundaryEdges << " boundary edges (informational).</p>\n";

  auto pairTable = [&](const char* title, const std::vector<FacePair>& v, bool dist) {
    if (v.empty()) return;
    h << "<h3>" << title << "</h3>\n<table><tr><th>faces</th><th>pieces</th><th>position (mm)</th>"
      << (dist ? "<th>distance (mm)</th>" : "") << "</tr>\n";
    for (const auto& p : v)
      h << "<tr><td>" << p.a << ", " << p.b << "</td><td>" << p.pieceA << ", " << p.pieceB << "</td><td>" << pos(p.position)
        << "</td>" << (dist ? "<td>" + fmt(p.distance) + "</td>" : "") << "</tr>\n";
    h << "</table>\n";
  };
  auto faceTable = [&](const char* title, const std::vector<FaceFinding>& v, const char* what) {
    if (v.empty()) return;
    h << "<h3>" << title << "</h3>\n<table><tr><th>face</th><th>piece</th><th>position (mm)</th><th>" << what << "</th></tr>\n";
    for (const auto& f : v)
      h << "<tr><td>" << f.face << "</td><td>" << f.piece << "</td><td>" << pos(f.position) << "</td><td>" << fmt(f.value)
        << "</td></tr>\n";
    h << "</table>\n";
  };
  auto edgeTable = [&](const char* title, const std::vector<EdgeFinding>& v) {
    if (v.empty()) return;
    h << "<h3>" << title << "</h3>\n<table><tr><th>vertices</th><th>faces</th><th>position (mm)</th></tr>\n";
    for (const auto& e : v) {
      h << "<tr><td>" << e.v0 << ", " << e.v1 << "</td><td>";
      for (std::size_t i = 0; i < e.faces.size(); ++i) h << (i ? ", " : "") << e.faces[i];
      h << "</td><td>" << pos(e.position) << "</td></tr>\n";
    }
    h << "</table>\n";
  };
  auto threadTable = [&](const char* title, const std::vector<ThreadFinding>& v, ThreadCheck check) {
    if (v.empty()) return;
    const bool thread = check == ThreadCheck::Thread;
    h << "<h3>" << title << "</h3>\n<table><tr><th>polyline, segment</th><th>"
      << (thread ? "other polyline, segment" : check == ThreadCheck::Loose ? "nearest face (piece)" : "face (piece)")
      << "</th><th>position (mm)</th><th>"
      << (check == ThreadCheck::Fabric ? "nearest puncture (mm)" : thread ? "distance (mm)" : "distance to fabric (mm)")
      << "</th></tr>\n";
    for (const auto& t : v) {
      h << "<tr><td>" << t.polyline << (t.name.empty() ? "" : " (" + xmlEscape(t.name) + ")") << ", " << t.segment << "</td><td>";
      if (thread) h << t.otherPolyline << ", " << t.otherSegment;
      else h << t.face << " (" << t.piece << ")";
      h << "</td><td>" << pos(t.position) << "</td><td>"
        << (std::isfinite(t.distance) ? fmt(t.distance) : check == ThreadCheck::Fabric ? "none declared" : "no face near")
        << "</td></tr>\n";
    }
    h << "</table>\n";
  };
  if (bad || r.hasWarnings()) h << "<h2>Worst offenders</h2>\n";
  pairTable("Self-intersecting face pairs", r.intersections, false);
  threadTable("Threads crossing fabric", r.threadFabric, ThreadCheck::Fabric);
  threadTable("Threads crossing threads", r.threadThread, ThreadCheck::Thread);
  threadTable("Thread segments in air (farthest first)", r.threadLoose, ThreadCheck::Loose);
  pairTable("Near-contacts (closest first)", r.nearContacts, true);
  faceTable("Degenerate faces", r.degenerates, "area (mm&sup2;)");
  faceTable("Needle faces (worst first)", r.needles, "longest / shortest edge");
  edgeTable("Non-manifold edges", r.nonManifold);
  edgeTable("Inconsistently oriented neighbours", r.flipped);

  h << "<h2 id=\"pictures\">Pictures</h2>\n";
  if (in.render.images.empty()) {
    h << "<p class=\"warn\">No pictures: " << xmlEscape(in.render.message.empty() ? in.render.status : in.render.message) << "</p>\n";
  } else {
    h << "<p>Right side in the piece colour (or the file's colours), wrong side (back faces) a dark grey version of it; intersecting "
         "faces red, near-contacts orange; threads dark, declared punctures green, thread crossings red dots.</p>\n";
    for (const char* kind : {"view", "closeup", "section"}) {
      bool any = false;
      for (const auto& im : in.render.images)
        if (im.kind == kind) {
          if (!any)
            h << "<h3>" << (std::string(kind) == "view" ? "Whole mesh" : std::string(kind) == "closeup" ? "Close-ups" : "Cross-sections")
              << "</h3>\n";
          any = true;
          h << "<figure><a href=\"" << xmlEscape(im.file) << "\"><img src=\"" << xmlEscape(im.file) << "\" alt=\"" << xmlEscape(im.caption)
            << "\"></a><figcaption>" << xmlEscape(im.caption) << "</figcaption></figure>\n";
        }
    }
  }
  h << "<h2>Timings</h2>\n<table><tr><th>stage</th><th>seconds</th></tr>\n<tr><td>read</td><td>" << fmt(in.readSeconds)
    << "</td></tr>\n";
  for (const auto& [name, s] : r.timings) h << "<tr><td>" << xmlEscape(name) << "</td><td>" << fmt(s) << "</td></tr>\n";
  h << "<tr><td>render</td><td>" << fmt(in.render.seconds) << "</td></tr>\n</table>\n";
  h << "<p>Machine-readable: <a href=\"report.json\">report.json</a>.</p>\n</body></html>\n";
  return h.str();
}

Status writeReport(const std::string& dir, const ReportInputs& in) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::failure(ExitCode::WriteFailed, formatLocated(dir, "", "cannot create the report folder: " + ec.message()));
  Status s = writeFileAtomic(dir + "/report.json", reportJson(in).dump(2) + "\n");
  if (!s.ok()) return s;
  return writeFileAtomic(dir + "/report.html", reportHtml(in));
}

}  // namespace trueseams::validate
