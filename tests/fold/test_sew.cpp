// The construction on the flat two-panel fixture, measured on the lifted output the way a
// user would look at it: layers crossed by a ray along the surface normal, lengths across
// the seam, where each variation puts its allowances.
#include <map>

#include "fabric/fabric_locality.h"
#include "fold/fold_test_support.h"

using namespace trueseams;
using namespace trueseams::test;

namespace {

/// The seam of the two-panel fixture lies at x = 200 mm in 3D (panel A left of it, B right).
constexpr double kSeamX = 200;

struct Stack {
  int a = 0, b = 0;  ///< most layers crossed left of the seam (A's side) and right of it
};

/// Most layers a vertical ray crosses, on each side of x = centre, between x = from and
/// x = to, at 25 heights y along the seam. Rays sit between mesh rows (irrational steps).
Stack raycastStack(const FoldedCase& f, double centre, double from, double to) {
  const auto tris = outputTriangles(f.prepared);
  VerticalRays rays(f.lifted.positions, tris, 1.0);
  Stack s;
  for (int k = 0; k < 25; ++k) {
    const double y = 20.0 + 260.0 * (k + 0.37) / 25;
    for (double x = from; x <= to; x += 0.0173) {
      const int n = rays.count(x, y);
      (x < centre ? s.a : s.b) = std::max(x < centre ? s.a : s.b, n);
    }
  }
  return s;
}

}  // namespace

TEST_CASE("ray casting through the folded seam finds each type's stack of layers", "[fold][sew]") {
  struct Expect {
    std::string type, variation;
    int a, b;  // most layers left / right of the seam line
  };
  // From the construction of each seam (ISO 4916; the list), not from the tables.
  const std::vector<Expect> cases = {
      {"SSa 1.01", "open/inside", 2, 2},    {"SSa 1.01", "open/outside", 2, 2},
      {"SSa 1.01", "side-a/inside", 3, 1},  {"SSa 1.01", "side-a/outside", 3, 1},
      {"SSa 1.01", "side-b/inside", 1, 3},  {"SSa 1.01", "side-b/outside", 1, 3},
      {"LSb 2.02.01", "a-over-b", 3, 1},    {"LSb 2.02.01", "b-over-a", 1, 3},
      {"LSq 2.02.03", "a-over-b", 3, 1},    {"LSc 2.04.01", "a-over-b", 4, 4},
      {"LSc 2.04.06", "b-over-a", 4, 4},
  };
  for (const auto& e : cases) {
    SECTION(e.type + " " + e.variation) {
      FoldCase c;
      c.seamType = e.type;
      c.variation = e.variation;
      const FoldedCase f = sewCase(c);
      const Stack s = raycastStack(f, kSeamX, kSeamX - 15, kSeamX + 15);
      CHECK(s.a == e.a);
      CHECK(s.b == e.b);
    }
  }
}

TEST_CASE("hems and piece folds stack their layers where the ray crosses them", "[fold][sew]") {
  struct Expect {
    std::string hem, hemVariation, fold;
    int layers;
  };
  const std::vector<Expect> cases = {{"EFa 6.02.01", "inside", "", 2},
                                     {"EFa 6.02.01", "outside", "", 2},
                                     {"EFb 6.03.01", "inside", "", 3},
                                     {"", "", "right-side-out", 2},
                                     {"", "", "wrong-side-out", 2}};
  for (const auto& e : cases) {
    SECTION(e.hem + e.hemVariation + e.fold) {
      FoldCase c;
      c.hemType = e.hem;
      c.hemVariation = e.hemVariation;
      c.foldVariation = e.fold;
      const FoldedCase f = sewCase(c);
      // Hem: panel A's left edge at x = 0; fold: panel B's middle, x = 300 in 3D.
      const double centre = e.fold.empty() ? 0.0 : 300.0;
      const Stack s = raycastStack(f, centre, centre - 15, centre + 15);
      // The hem's edge has A's fabric on its right (x > 0), the fold line keeps B's part on
      // its left (x < 300); nothing is left beyond the edge or the line.
      const int kept = e.fold.empty() ? s.b : s.a, beyond = e.fold.empty() ? s.a : s.b;
      CHECK(kept == e.layers);
      CHECK(beyond == 0);
    }
  }
}

TEST_CASE("folding keeps fabric lengths across the seam and along flat parts", "[fold][sew]") {
  for (const std::string type : {"SSa 1.01", "LSc 2.04.01"}) {
    SECTION(type) {
      FoldCase c;
      c.seamType = type;
      c.variation = type == "SSa 1.01" ? "side-a/inside" : "a-over-b";
      const FoldedCase f = sewCase(c);
      const PreparedFabric& pf = f.prepared;
      // Rows across the seam: slice every piece's fabric with planes y = const (the flat
      // fixture is isometric, y in 3D is y in the pattern): the folded slice, from the
      // interior through the folds to the raw edge, must be as long as the cut fabric's.
      for (double y : {40.3, 150.7, 260.1}) {
        for (size_t pi = 0; pi < pf.fabric.size(); ++pi) {
          const FabricMesh& m = pf.fabric[pi];
          double l3 = 0, l2 = 0;
          for (const auto& t : m.triangles) {
            std::vector<std::pair<Vec3d, Vec2d>> cut;
            for (int e = 0; e < 3; ++e) {
              const int a = t[e], b = t[(e + 1) % 3];
              const double ya = m.positions[a][1] - y, yb = m.positions[b][1] - y;
              if ((ya > 0) == (yb > 0)) continue;
              const double s = ya / (ya - yb);
              const Vec3d& pa = f.lifted.positions[pf.nodeOffset[pi] + a];
              const Vec3d& pb = f.lifted.positions[pf.nodeOffset[pi] + b];
              cut.push_back({pa + s * (pb - pa), m.positions[a] + s * (m.positions[b] - m.positions[a])});
            }
            if (cut.size() == 2) {
              l3 += (cut[0].first - cut[1].first).norm();
              l2 += (cut[0].second - cut[1].second).norm();
            }
          }
          INFO("piece " << pi << " at y = " << y << ": 3D " << l3 << " mm, cut " << l2 << " mm");
          CHECK(l3 == Approx(l2).epsilon(0.02));
        }
      }
      // Edges off the fold arcs keep their length: both ends flat in every operation that
      // captured them (heading 0 or π).
      std::vector<char> onArc(pf.nodes.size(), 0);
      for (const auto& op : pf.sewing.operations)
        for (const auto& cn : op.captured) {
          const double a = std::abs(std::fmod(cn.heading, M_PI));
          if (std::min(a, M_PI - a) > 1e-9) onArc[pf.nodeOffset[pf.sewing.nodeMesh[cn.node]] + pf.sewing.nodeLocal[cn.node]] = 1;
        }
      int checked = 0;
      double worst = 0;
      for (size_t pi = 0; pi < pf.fabric.size(); ++pi)
        for (const auto& t : pf.fabric[pi].triangles)
          for (int e = 0; e < 3; ++e) {
            const int a = pf.nodeOffset[pi] + t[e], b = pf.nodeOffset[pi] + t[(e + 1) % 3];
            if (onArc[a] || onArc[b]) continue;
            const double l2 = (pf.fabric[pi].positions[t[e]] - pf.fabric[pi].positions[t[(e + 1) % 3]]).norm();
            const double l3 = (f.lifted.positions[a] - f.lifted.positions[b]).norm();
            worst = std::max(worst, std::abs(l3 / l2 - 1));
            ++checked;
          }
      CHECK(checked > 10000);
      CHECK(worst < 0.02);
    }
  }
}

TEST_CASE("the six SSa 1.01 variations lay the allowances where Fig. 13 says", "[fold][sew]") {
  struct Expect {
    std::string variation;
    double aSide, bSide;  // where each allowance ends: -1 under A (x < 200), +1 under B
    double h;             // -1 inside (h < 0), +1 outside
  };
  const std::vector<Expect> cases = {{"open/inside", -1, +1, -1},  {"open/outside", -1, +1, +1},
                                     {"side-a/inside", -1, -1, -1}, {"side-a/outside", -1, -1, +1},
                                     {"side-b/inside", +1, +1, -1}, {"side-b/outside", +1, +1, +1}};
  std::map<std::string, std::vector<double>> signature;
  for (const auto& e : cases) {
    FoldCase c;
    c.variation = e.variation;
    const FoldedCase f = sewCase(c);
    const PreparedFabric& pf = f.prepared;
    // Allowance nodes: cut beyond their piece's seam line by more than the turns take.
    // A's seam line is x = 200 in its pattern, B's x = 250 (patterns laid 50 mm apart).
    int wrongSide = 0, wrongHeight = 0, counted = 0;
    double meanX = 0, meanZ = 0;
    for (int pi = 0; pi < 2; ++pi) {
      const FabricMesh& m = pf.fabric[pi];
      for (size_t n = 0; n < m.positions.size(); ++n) {
        const Vec2d& q = m.positions[n];
        const double u = pi == 0 ? q[0] - 200 : 250 - q[0];
        if (u < 3 || q[1] < 10 || q[1] > 290) continue;
        const Vec3d& p = f.lifted.positions[pf.nodeOffset[pi] + n];
        const double side = p[0] < kSeamX ? -1 : +1;
        if (side != (pi == 0 ? e.aSide : e.bSide)) ++wrongSide;
        if ((p[2] < 0 ? -1 : +1) != e.h) ++wrongHeight;
        meanX += p[0];
        meanZ += p[2];
        ++counted;
      }
    }
    INFO(e.variation);
    CHECK(counted > 1000);
    CHECK(wrongSide == 0);
    CHECK(wrongHeight == 0);
    signature[e.variation] = {meanX / counted, meanZ / counted};
  }
  // Six different geometries.
  for (auto a = signature.begin(); a != signature.end(); ++a)
    for (auto b = std::next(a); b != signature.end(); ++b) {
      INFO(a->first << " vs " << b->first);
      CHECK(std::abs(a->second[0] - b->second[0]) + std::abs(a->second[1] - b->second[1]) > 0.1);
    }
}

TEST_CASE("no fabric node is lost or duplicated, and every one is supported", "[fold][sew]") {
  FoldCase c;
  c.seamType = "LSc 2.04.01";
  c.variation = "a-over-b";
  c.hemType = "EFb 6.03.01";
  c.hemVariation = "inside";
  const FoldedCase f = sewCase(c);
  const PreparedFabric& pf = f.prepared;
  size_t nodes = 0;
  for (const auto& m : pf.fabric) nodes += m.positions.size();
  CHECK(static_cast<int>(nodes) == pf.sewing.nodesAfter);
  CHECK(pf.sewing.nodesAfter > pf.sewing.nodesBefore);  // the folds were refined
  CHECK(pf.nodes.size() == nodes);
  CHECK(f.lifted.positions.size() == nodes);
  // Every global node id maps to one mesh slot and every slot is mapped once.
  CHECK(nodesLostOrDuplicated(pf) == 0);
  for (const auto& s : pf.nodes) {
    REQUIRE(s.piece >= 0);
    REQUIRE(s.face >= 0);
  }
  // Some allowance moved onto the other piece (§5.3): the felled seam hooks both ways.
  int changed = 0;
  for (const auto& op : pf.sewing.operations) changed += op.figures.changedPiece[0] + op.figures.changedPiece[1];
  CHECK(changed > 100);
}

TEST_CASE("a 180 degree turn reads as a round edge: at least four edges across it", "[fold][sew]") {
  FoldCase c;  // SSa open: each allowance turns 180° under its piece
  const FoldedCase f = sewCase(c);
  const PreparedFabric& pf = f.prepared;
  const auto& op = pf.sewing.operations.at(0);
  std::vector<int> rec(pf.nodes.size(), -1);
  for (size_t k = 0; k < op.captured.size(); ++k) {
    const auto& cn = op.captured[k];
    rec[pf.nodeOffset[pf.sewing.nodeMesh[cn.node]] + pf.sewing.nodeLocal[cn.node]] = static_cast<int>(k);
  }
  // No fabric edge spans more than a quarter of a right angle of the turn, so any path of
  // edges across the 180° turn has at least four of them.
  double worst = 0;
  int acrossTurn = 0;
  for (size_t pi = 0; pi < pf.fabric.size(); ++pi)
    for (const auto& t : pf.fabric[pi].triangles)
      for (int e = 0; e < 3; ++e) {
        const int a = rec[pf.nodeOffset[pi] + t[e]], b = rec[pf.nodeOffset[pi] + t[(e + 1) % 3]];
        if (a < 0 || b < 0 || op.captured[a].side != op.captured[b].side) continue;
        const double turn = std::abs(op.captured[a].heading - op.captured[b].heading);
        worst = std::max(worst, turn);
        if (turn > 1e-6) ++acrossTurn;
      }
  CHECK(acrossTurn > 1000);
  CHECK(worst <= M_PI / 4 + 1e-9);
}

TEST_CASE("folding is scale invariant: the same seam at 1e-3 and 1e3 times the size", "[fold][sew]") {
  // A thin fabric (0.05 mm), so that at 1e3 times the size it is still one a plan accepts.
  std::vector<double> depth;
  for (double scale : {1e-3, 1.0, 1e3}) {
    FoldCase c;
    c.scale = scale;
    c.thickness = 0.05;
    const FoldedCase f = sewCase(c);
    double lowest = 0;
    for (const auto& p : f.lifted.positions) lowest = std::min(lowest, p[2]);
    depth.push_back(lowest / scale);
    CHECK(f.prepared.sewing.operations.at(0).figures.maxLayers == 2);
  }
  CHECK(depth[0] == Approx(depth[1]).epsilon(1e-6));
  CHECK(depth[2] == Approx(depth[1]).epsilon(1e-6));
  CHECK(depth[1] < -0.05);  // the allowance lies a layer and a clearance under the piece
}

TEST_CASE("ironing rest angles: each 180 degree turn bends the fabric by pi along the seam", "[fold][sew]") {
  FoldCase c;  // SSa open/inside: two turns under their pieces, 300 mm long
  const FoldedCase f = sewCase(c);
  // Σ θ_e |e| = 2 ∫ H dA (the discrete mean curvature integral): a half cylinder of any
  // radius along a length L gives π L. The turns fold away from the right side: negative.
  double integral = 0;
  for (const auto& ra : f.lifted.restAngles) integral += ra.angle * (f.lifted.positions[ra.a] - f.lifted.positions[ra.b]).norm();
  CHECK(integral == Approx(-2 * M_PI * 300).epsilon(0.05));
  // Nothing else is bent: edges far from the seam rest flat.
  for (const auto& ra : f.lifted.restAngles) {
    const double x = 0.5 * (f.lifted.positions[ra.a][0] + f.lifted.positions[ra.b][0]);
    REQUIRE(std::abs(x - kSeamX) < 15);
  }
  CHECK(lift::signedDihedral(Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(0.5, 1, 0), Vec3d(0.5, -1, 0.5)) > 0);
}

TEST_CASE("a lapped seam's nodes on its seamline stay on their own piece", "[fold][sew]") {
  // A node the profile leaves where it is moves to the partner's piece only from beyond the
  // seamline (§5.3). One on the seamline, within rounding, is its own piece's (locate takes
  // it so): sent across, a later hem folded it with the partner's hem, its neighbours with
  // their own (the GarmentCode skirt's LSb side seams under EFa hems: 62 intersecting pairs
  // at the back hem's corners, 39 once kept).
  for (const std::string fixture : {"asymmetric_curved", "two_panels"}) {
    FoldCase c;
    c.fixture = fixture;
    c.seamType = "LSb 2.02.01";
    c.variation = "a-over-b";
    const FoldedCase f = sewCase(c);
    const auto& pf = f.prepared;
    const auto& op = pf.sewing.operations.at(0);
    int onLine = 0, kept = 0;
    for (const auto& cn : op.captured) {
      if (cn.moved || std::abs(cn.at.u) > 1e-4) continue;
      ++onLine;
      const int n = pf.nodeOffset[pf.sewing.nodeMesh[cn.node]] + pf.sewing.nodeLocal[cn.node];
      if (pf.nodes[n].piece == op.seamline.sides[cn.side].pieceOf(cn.at.segment)) ++kept;
    }
    INFO(fixture << ": " << kept << " of " << onLine << " unmoved nodes on the seamline kept on their piece");
    CHECK(onLine > 50);
    CHECK(kept == onLine);
  }
}

TEST_CASE("after folding's refinement each fabric mesh is numbered for locality, its cut supports kept", "[fold][sew]") {
  // The refinement's split nodes are renumbered among the meshed ones (fabric_mesh.h
  // renumberForLocality): triangles sorted by their lowest node, a triangle's nodes close in
  // the order, and every node's rest support still at its cut position.
  FoldCase c;
  c.fixture = "t_shape";
  c.variation = "side-a/inside";
  const FoldedCase f = sewCase(c);
  const auto& pf = f.prepared;
  REQUIRE(pf.sewing.splitEdges > 100);
  const lift::SeamedSurface surface = lift::buildSeamedSurface(pf.garment);
  for (size_t m = 0; m < pf.fabric.size(); ++m) {
    const FabricMesh& fm = pf.fabric[m];
    const test::MeshLocality l = test::meshLocality(fm);
    INFO("mesh " << m << ": " << fm.positions.size() << " nodes, median spread " << l.medianSpread);
    CHECK(l.sortedByLowestNode);
    CHECK(l.medianSpread * 100 < static_cast<int>(fm.positions.size()));
    double worst = 0;
    for (size_t n = 0; n < fm.positions.size(); ++n)
      worst = std::max(worst, (lift::supportPatternPosition(surface, pf.restNodes[pf.nodeOffset[m] + n]) - fm.positions[n]).norm());
    CHECK(worst < 1e-6);
  }
}

namespace {

/// `job` cut and meshed, not sewn: the fabric meshes sewGarment takes.
PreparedFabric meshedUnsewn(const Job& job) {
  ApplyOptions o;
  o.fold = false;
  o.stitch = false;
  o.keepFabricSupport = true;  // the tests sew these meshes: sewGarment reads their supports
  PreparedFabric pf = prepareFabric(job, o);
  INFO(pf.status.message);
  REQUIRE(pf.status.ok());
  return pf;
}

}  // namespace

TEST_CASE("a sewing that fails leaves the fabric meshes as they were, one that succeeds refines them", "[fold][sew]") {
  // sewGarment works on the caller's meshes without a copy of them (a garment's meshes are
  // ~85 bytes a node): only the refinement and the commit change them, after every
  // operation has sewn.
  auto same = [](const std::vector<FabricMesh>& a, const std::vector<FabricMesh>& b) {
    if (a.size() != b.size()) return false;
    for (size_t m = 0; m < a.size(); ++m) {
      if (a[m].positions != b[m].positions || a[m].triangles != b[m].triangles || a[m].height != b[m].height ||
          a[m].band != b[m].band || a[m].onSeamLine != b[m].onSeamLine || a[m].support.size() != b[m].support.size())
        return false;
      for (size_t n = 0; n < a[m].support.size(); ++n) {
        const NodeSupport &x = a[m].support[n], &y = b[m].support[n];
        if (x.piece != y.piece || x.triangle != y.triangle || x.bary != y.bary || x.outside != y.outside) return false;
      }
    }
    return true;
  };
  for (const double allowance : {1.0, 10.0}) {
    CAPTURE(allowance);
    FoldCase c;
    c.hemType = "EFb 6.03.01";  // a double turn: 1 mm is too short for it
    c.allowance = allowance;
    const Job job = foldCaseJob(c);
    const PreparedFabric pf = meshedUnsewn(job);
    std::vector<FabricMesh> meshes = pf.fabric;
    const fold::SewResult r = fold::sewGarment(pf.garment, pf.resolved, job.plan.fabrics, job.plan.resolution, meshes);
    if (allowance < 5) {
      INFO(r.status.message);
      CHECK(r.status.code == ExitCode::BadInput);
      CHECK(same(meshes, pf.fabric));
    } else {
      REQUIRE(r.status.ok());
      CHECK(r.nodesAfter > r.nodesBefore);
      CHECK_FALSE(same(meshes, pf.fabric));
    }
  }
}

TEST_CASE("an earlier seam's threads take room in a later seam's heightmap, a thread on each face", "[fold][sew]") {
  // §8 after §5.2: the T-shape's second seam turns the first one's stitched stack; with
  // threadsTakeRoom its plates there are thicker by the first seam's needle thread above
  // and its bobbin below, and the first seam's own plates do not change. Pressed to one
  // side, so that the rows run through the layers (pressed open, a row runs between the
  // two turns, in the ditch, where no fabric node lies within a thread of it). A thin
  // fabric, so that at 1e3 times the size it is still one a plan accepts.
  for (const double scale : {1e-3, 1.0, 1e3}) {
    CAPTURE(scale);
    FoldCase c;
    c.fixture = "t_shape";
    c.variation = "side-a/inside";
    c.thickness = 0.05;
    c.scale = scale;
    const Job job = foldCaseJob(c);
    const PreparedFabric pf = meshedUnsewn(job);
    std::array<fold::SewResult, 2> r;
    for (int room = 0; room < 2; ++room) {
      std::vector<FabricMesh> meshes = pf.fabric;
      fold::SewOptions so;
      so.threadsTakeRoom = room == 1;
      r[room] = fold::sewGarment(pf.garment, pf.resolved, job.plan.fabrics, job.plan.resolution, meshes, so);
      INFO(r[room].status.message);
      REQUIRE(r[room].status.ok());
      REQUIRE(r[room].operations.size() == 2);
    }
    const double d = 0.2 * scale;  // the fixture plan's thread diameter
    // Seam 2's side on the first seam's pieces crosses its stack; its other side (the
    // third piece) crosses no earlier seam.
    int crossing = 0;
    for (int s = 0; s < 2; ++s) {
      CHECK(r[1].operations[0].figures.maxPlate[s] == Approx(r[0].operations[0].figures.maxPlate[s]));
      const double grown = r[1].operations[1].figures.maxPlate[s] - r[0].operations[1].figures.maxPlate[s];
      CAPTURE(s, grown, d);
      CHECK(grown <= 2 * d * (1 + 1e-9));
      CHECK((std::abs(grown) <= 1e-9 * scale || grown >= 1.5 * d));
      crossing += grown >= 1.5 * d;
    }
    CHECK(crossing == 1);
  }
}
