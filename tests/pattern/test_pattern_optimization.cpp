// Pattern-space optimisation (§6.2, Eq. 7), on the asymmetric curved fixture of Figs. 11/12
// with its seam 2: a band sewn after the curved seam to the left edges of both pieces,
// across the curved seam's end, where the curved seam's two sides differ by 8 % per segment
// in pattern length (A's convex edge against B's flatter one).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "fold/fold_test_support.h"
#include "trueseams/pattern/pattern_optimization.h"
#include "trueseams/pipeline/apply.h"
#include "trueseams/seamline/build_seamline.h"

using namespace trueseams;

namespace {

/// The fixture and its plan at `scale`, as the folding tests write and load them.
Job fixtureJob(const std::string& name, double scale, bool laterSeam) {
  test::FoldCase c;
  c.fixture = name;
  c.scale = scale;
  c.laterSeam = laterSeam;
  c.thickness = 0.5 * std::min(scale, 1.0) / scale;  // the pattern stage does not read it; 500 mm would be refused
  return test::foldCaseJob(c);
}

std::vector<pattern::OperationSeamline> seamlinesOf(const Job& job, double capture) {
  std::vector<pattern::OperationSeamline> ops;
  for (const auto& ro : job.resolved.operations) {
    auto br = seamline::buildSeamline(job.garment, ro, 0.0, {{0.0, 0.0}});
    REQUIRE(br.status.ok());
    pattern::OperationSeamline os;
    os.seamline = br.seamline;
    os.capture = {{capture, capture}};
    os.constrainable = ro.op.kind == OperationKind::Seam && os.seamline.sideCount == 2;
    ops.push_back(os);
  }
  return ops;
}

double turning(const Vec2d& p0, const Vec2d& p1, const Vec2d& p2) {
  const Vec2d d1 = p1 - p0, d2 = p2 - p1;
  return std::atan2(d1[0] * d2[1] - d1[1] * d2[0], d1 | d2);
}

double segmentDistance(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d d = b - a;
  const double t = std::clamp(((p - a) | d) / d.sqrnorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

}  // namespace

TEST_CASE("pattern optimisation makes the flagged ends of the curved seam congruent, at every scale", "[pattern]") {
  std::vector<double> relative;  // largest displacement / scale
  for (double scale : {1e-3, 1.0, 1e3}) {
    INFO("scale " << scale);
    const Job job = fixtureJob("asymmetric_curved", scale, true);
    const Garment before = job.garment;
    const double capture = 15 * scale;
    const auto ops = seamlinesOf(job, capture);
    pattern::PatternOptions po;
    const pattern::PatternResult r = pattern::optimizePattern(job.garment, ops, po);
    INFO(r.status.message);
    REQUIRE(r.status.ok());
    CHECK(r.changed);
    // 15 mm of the band's capture over 10 mm segments: the curved seam's two end segments
    // on each side at least, each with its partner.
    CHECK(r.flaggedPairs >= 2);
    CHECK(r.lengthMismatchBefore > 0.05);
    CHECK(r.lengthMismatchAfter <= po.lengthTolerance);
    CHECK(r.angleMismatchAfter <= po.angleTolerance);

    // Checked again here, independently, on the returned pattern.
    const auto flags = pattern::flagSegments(ops);
    const auto& A = ops[0].seamline.sides[0];
    const auto& B = ops[0].seamline.sides[1];
    const int K = A.segments();
    auto at = [&](const seamline::SeamlineSide& s, int v) { return r.pattern[s.vertexPiece[v]][s.vertexMesh[v]]; };
    int pairs = 0;
    for (int k = 0; k < K; ++k) {
      REQUIRE(flags[0][0][k] == flags[0][1][K - 1 - k]);  // a flag holds for both partners
      if (!flags[0][0][k]) continue;
      ++pairs;
      const int a = A.segmentStart[k], b = B.segmentStart[K - 1 - k];
      const double la = (at(A, a + 1) - at(A, a)).norm(), lb = (at(B, b + 1) - at(B, b)).norm();
      CHECK(std::abs(la - lb) <= 2e-4 * std::max(la, lb));
      if (k + 1 < K && flags[0][0][k + 1])
        CHECK(std::abs(turning(at(A, a), at(A, a + 1), at(A, a + 2)) + turning(at(B, b - 1), at(B, b), at(B, b + 1))) <= 2e-4);
    }
    CHECK(pairs == r.flaggedPairs);
    // Only the segments near the band: the curved seam's middle is left as it is.
    CHECK(pairs < K / 2);
    // The band itself is a later seam: never flagged.
    CHECK(std::none_of(flags[1][0].begin(), flags[1][0].end(), [](bool f) { return f; }));

    // The input garment is untouched; vertices beyond the free band do not move; no
    // triangle turns over; the deformation is what the result says.
    double largest = 0;
    for (size_t pi = 0; pi < before.pieces.size(); ++pi) {
      const Piece& p = job.garment.pieces[pi];
      for (auto v : p.mesh.vertices()) {
        REQUIRE(p.pattern(v) == before.pieces[pi].pattern(v));
        const Vec2d moved = r.pattern[pi][v.idx()];
        largest = std::max(largest, (moved - p.pattern(v)).norm());
        double nearest = 1e300;
        for (int s = 0; s < 2; ++s) {
          const auto& side = ops[0].seamline.sides[s];
          for (int k = 0; k < side.segments(); ++k) {
            const int w = side.segmentStart[k];
            if (!flags[0][s][k] || side.vertexPiece[w] != static_cast<int>(pi)) continue;
            nearest = std::min(nearest, segmentDistance(p.pattern(v), side.points[w], side.points[w + 1]));
          }
        }
        if (nearest > po.freeRadius * capture * 1.001) REQUIRE(moved == p.pattern(v));
      }
      for (auto f : p.mesh.faces()) {
        std::vector<Vec2d> q, q0;
        for (auto v : p.mesh.fv_range(f)) {
          q.push_back(r.pattern[pi][v.idx()]);
          q0.push_back(p.pattern(v));
        }
        auto area = [](const std::vector<Vec2d>& t) {
          return (t[1] - t[0])[0] * (t[2] - t[0])[1] - (t[1] - t[0])[1] * (t[2] - t[0])[0];
        };
        CHECK(area(q) * area(q0) > 0);
      }
    }
    CHECK(largest == Approx(r.maxDeformation).epsilon(1e-12));
    // "Very little deformation" (§6.2; Fig. 11: 0-2 mm): under 2 mm at unit scale, and the
    // same figure relative to the size at every scale.
    CHECK(r.maxDeformation < 2 * scale);
    CHECK(r.maxDeformation > 0.05 * scale);
    relative.push_back(r.maxDeformation / scale);
  }
  REQUIRE(relative.size() == 3);
  CHECK(relative[0] == Approx(relative[1]).epsilon(1e-4));
  CHECK(relative[2] == Approx(relative[1]).epsilon(1e-4));
}

TEST_CASE("pattern optimisation that misses its constraints gives back the input pattern and says why", "[pattern]") {
  const Job job = fixtureJob("asymmetric_curved", 1.0, true);
  const auto ops = seamlinesOf(job, 15);
  pattern::PatternOptions po;
  po.maxIterations = 1;  // measured: two steps reach 1e-4
  po.lengthTolerance = 1e-9;
  const pattern::PatternResult r = pattern::optimizePattern(job.garment, ops, po);
  CHECK(r.status.code == ExitCode::NotConverged);
  CHECK_THAT(r.status.message, Catch::Contains("the input pattern is used"));
  CHECK(r.iterations == 1);
  CHECK_FALSE(r.changed);
  CHECK(r.maxDeformation == 0);
  CHECK(r.lengthMismatchAfter == r.lengthMismatchBefore);
  for (size_t pi = 0; pi < job.garment.pieces.size(); ++pi)
    for (auto v : job.garment.pieces[pi].mesh.vertices())
      REQUIRE(r.pattern[pi][v.idx()] == job.garment.pieces[pi].pattern(v));
}

TEST_CASE("pattern optimisation leaves a symmetric seam alone", "[pattern]") {
  const Job job = fixtureJob("t_shape", 1.0, false);
  const auto ops = seamlinesOf(job, 15);
  const pattern::PatternResult r = pattern::optimizePattern(job.garment, ops);
  REQUIRE(r.status.ok());
  CHECK(r.flaggedPairs > 0);  // seam 2 crosses seam 1's end
  CHECK(r.lengthMismatchBefore < 1e-9);
  CHECK_FALSE(r.changed);
  CHECK(r.maxDeformation == 0);
}

namespace {

/// Seam 2's seamline space across the curved seam: for the nodes seam 2 captured that lie
/// on the curved seam (cut on its seamline, on piece A or on piece B), their u in seam 2's
/// space against their 3D distance t from the curved seam's end. Where the space is
/// continuous, A's and B's nodes at the same t have the same u. Gathers the gap
/// u_B(t) − u_A(t) over B's nodes with t in [1 mm, `reach`], A's u interpolated at t.
/// The curved seam's angle shows as the gap's slope in t (a turning mismatch of δ rad
/// opens ≈ δ·t); a constant part is the seam-2 seamline's own offset at the A/B junction.
struct Continuity {
  double lowestGap = 1e300, highestGap = -1e300;
  int nodesA = 0, nodesB = 0, samples = 0;
  double spread() const { return highestGap - lowestGap; }
};

Continuity acrossCurvedSeam(const PreparedFabric& pf, double reach) {
  const Garment& g = pf.garment;
  const int pa = g.findPiece("A"), pb = g.findPiece("B");
  REQUIRE(pa >= 0);
  REQUIRE(pb >= 0);
  const auto& curved = pf.sewing.operations.at(0).seamline.sides[0];  // on A
  std::vector<Vec3d> line;
  for (size_t v = 0; v < curved.points.size(); ++v)
    line.push_back(g.pieces[pa].mesh.point(VertexHandle(curved.vertexMesh[v])));
  const Vec3d corner = line.front();  // A's bottom-left corner: the band's seam crosses here
  auto onLine = [&](const Vec3d& p) {
    double best = 1e300;
    for (size_t k = 0; k + 1 < line.size(); ++k) {
      const Vec3d d = line[k + 1] - line[k];
      const double t = std::clamp(((p - line[k]) | d) / d.sqrnorm(), 0.0, 1.0);
      best = std::min(best, (p - (line[k] + t * d)).norm());
    }
    return best < 1e-4;
  };
  std::map<int, std::vector<std::pair<double, double>>> byPiece;  // piece -> (t, u)
  for (const auto& c : pf.sewing.operations.at(1).captured) {
    if (c.side != 0) continue;
    const int mesh = pf.sewing.nodeMesh[c.node], local = pf.sewing.nodeLocal[c.node];
    if (mesh != pa && mesh != pb) continue;
    const lift::FabricNodeSupport& rest = pf.restNodes[pf.nodeOffset[mesh] + local];
    const Piece& p = g.pieces[rest.piece];
    Vec3d q(0, 0, 0);
    int k = 0;
    for (auto v : p.mesh.fv_range(FaceHandle(rest.face))) q += rest.bary[k++] * p.mesh.point(v);
    if (!onLine(q)) continue;
    byPiece[mesh].push_back({(q - corner).norm(), c.at.u});
  }
  Continuity out;
  auto& A = byPiece[pa];
  auto& B = byPiece[pb];
  std::sort(A.begin(), A.end());
  out.nodesA = static_cast<int>(A.size());
  out.nodesB = static_cast<int>(B.size());
  for (const auto& [t, u] : B) {
    if (t < 1 || t > reach) continue;
    auto hi = std::lower_bound(A.begin(), A.end(), std::make_pair(t, -1e300));
    if (hi == A.begin() || hi == A.end()) continue;
    auto lo = hi - 1;
    const double f = (t - lo->first) / (hi->first - lo->first);
    const double gap = u - (lo->second + f * (hi->second - lo->second));
    out.lowestGap = std::min(out.lowestGap, gap);
    out.highestGap = std::max(out.highestGap, gap);
    ++out.samples;
  }
  return out;
}

}  // namespace

TEST_CASE("seam 2's seamline space is continuous across the asymmetric curved seam only with the pattern optimisation",
          "[pattern][fold]") {
  const Job job = fixtureJob("asymmetric_curved", 1.0, true);
  for (bool optimize : {true, false}) {
    ApplyOptions o;
    o.keepCaptures = true;
    o.optimizePattern = optimize;
    const PreparedFabric pf = prepareFabric(job, o);
    INFO(pf.status.message);
    REQUIRE(pf.status.ok());
    const Continuity c = acrossCurvedSeam(pf, 12.0);
    INFO("pattern optimisation " << (optimize ? "on" : "off") << ": " << c.nodesA << " A and " << c.nodesB
                                 << " B nodes of the curved seam captured by seam 2; u gap at equal 3D distance from "
                                 << c.lowestGap << " to " << c.highestGap << " mm over " << c.samples << " nodes");
    REQUIRE(c.samples >= 10);
    // Measured: spread 0.027 mm with (gap 0.209-0.237), 0.87 mm without (0.264-1.130).
    if (optimize)
      CHECK(c.spread() < 0.1);
    else
      CHECK(c.spread() > 0.5);
    CHECK(std::abs(c.lowestGap) < 0.4);  // the junction's offset, the same either way
  }
}
