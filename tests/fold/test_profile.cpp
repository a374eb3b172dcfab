#include <catch2/catch.hpp>

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include <cmath>
#include <sstream>

#include "trueseams/fold/profile.h"
#include "trueseams/plan/catalog.h"

using namespace trueseams;
using namespace trueseams::fold;

namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<EK>;

Polygon toPolygon(const std::vector<Vec2d>& pts) {
  Polygon p;
  for (const auto& q : pts) p.push_back(EK::Point_2(q[0], q[1]));
  return p;
}

struct Sample {
  double ta, tb;        // plate thicknesses
  double asymA;         // fraction of A's plate below h = 0 (0.5 = centred)
  double wa, wb;
};

std::string describe(const SeamTypeInfo& t, const ProfileVariation& v, const Sample& s) {
  std::ostringstream o;
  o << t.names.front() << " " << v.name << ": TA " << s.ta << " (down fraction " << s.asymA << "), TB " << s.tb
    << ", wA " << s.wa << ", wB " << s.wb;
  return o.str();
}

ProfileInputs inputsFor(const Sample& s, int sides) {
  ProfileInputs in;
  in.plate[0] = {s.ta * (1 - s.asymA), s.ta * s.asymA};
  in.width[0] = s.wa;
  in.span[0] = 40;
  in.depth[0] = 30;
  in.thickness = s.ta;
  if (sides == 2) {
    in.plate[1] = {0.5 * s.tb, 0.5 * s.tb};
    in.width[1] = s.wb;
    in.span[1] = 40;
    in.depth[1] = 30;
    in.thickness = std::min(s.ta, s.tb);
  }
  in.clearance = 0.1 * in.thickness;
  return in;
}

/// Builds both sides' folded plate outlines; false (with `why`) when a side is infeasible.
bool outlines(const SeamTypeInfo& t, const ProfileVariation& v, const ProfileInputs& in, std::vector<Polygon>& out,
              std::string& why) {
  const int sides = t.sides == 2 ? 2 : 1;
  out.clear();
  CaptureRegion region;
  if (!captureWidths(*t.profile, v, in, sides, region, why)) return false;
  for (int s = 0; s < sides; ++s) {
    SideProfile sp;
    if (!buildSide(*t.profile, v, s, in, sp, why)) return false;
    // From well inside the piece (or the far edge of a side that moves whole) to the raw
    // edge (or the far edge of a folded half).
    const double from = capturesAll(*t.profile, v, s, true) ? -in.depth[s] : -(region.inside[s] + in.width[1 - s] + 5);
    const double to = capturesAll(*t.profile, v, s, false) ? in.span[s] : in.width[s];
    const auto pts = foldedPlateOutline(sp.path, in.plate[s], s, from, to);
    for (const auto& q : pts)
      if (!std::isfinite(q[0]) || !std::isfinite(q[1])) {
        why = std::string("side ") + "AB"[s] + ": the folded plate has non-finite points";
        return false;
      }
    Polygon p = toPolygon(pts);
    if (p.is_simple() && p.orientation() == CGAL::CLOCKWISE) p.reverse_orientation();
    out.push_back(std::move(p));
  }
  return true;
}

}  // namespace

TEST_CASE("every shipped seam profile keeps its plates disjoint in profile space", "[fold][profile]") {
  const Catalog& cat = defaultCatalog();
  int checked = 0, infeasible = 0, typesWithProfile = 0;
  std::vector<std::string> failures, infeasibleWide, infeasibleAll;
  for (const auto& t : cat.seamTypes) {
    if (!t.profile) continue;
    ++typesWithProfile;
    for (const auto& v : t.profile->variations)
      for (double ratio : {0.25, 0.5, 1.0, 2.0, 4.0})
        for (double asym : {0.5, 0.8})
          for (double wa : {5.0, 10.0, 15.0, 25.0})
            for (double wb : {5.0, 10.0, 15.0, 25.0}) {
              if (t.sides != 2 && (wb != 5.0 || ratio != 1.0)) continue;
              const Sample s{0.5, 0.5 * ratio, asym, wa, wb};
              const ProfileInputs in = inputsFor(s, t.sides == 2 ? 2 : 1);
              std::vector<Polygon> polys;
              std::string why;
              if (!outlines(t, v, in, polys, why)) {
                ++infeasible;
                infeasibleAll.push_back(describe(t, v, s) + ": " + why);
                // A real allowance (10 mm and up) on fabrics no thicker than 1 mm must fold.
                if (wa >= 10 && (t.sides != 2 || wb >= 10) && ratio <= 2)
                  infeasibleWide.push_back(describe(t, v, s) + ": " + why);
                continue;
              }
              ++checked;
              for (size_t k = 0; k < polys.size(); ++k)
                if (!polys[k].is_simple()) failures.push_back(describe(t, v, s) + ": side " + "AB"[k] + " folds into itself");
              if (polys.size() == 2 && polys[0].is_simple() && polys[1].is_simple() && CGAL::do_intersect(polys[0], polys[1]))
                failures.push_back(describe(t, v, s) + ": the two sides' plates overlap");
            }
  }
  CHECK(typesWithProfile >= 9);
  CHECK(checked > 500);
  for (const auto& f : failures) UNSCOPED_INFO(f);
  CHECK(failures.empty());
  for (const auto& f : infeasibleWide) UNSCOPED_INFO("infeasible: " + f);
  CHECK(infeasibleWide.empty());
  WARN("profiles checked: " << checked << ", infeasible (allowance too short for the plates): " << infeasible);
}

TEST_CASE("a requirement that fails names the least allowance that meets it, at any scale", "[fold][profile]") {
  // Each shipped path's failed requirement says how wide the allowance must be with the
  // plates given; at that width (rounded up to 4 digits) the same side builds past it, and
  // 0.2 % narrower it still fails there. Thick plates on narrow allowances make them fail.
  const Catalog& cat = defaultCatalog();
  int hinted = 0;
  for (double scale : {1e-3, 1.0, 1e3})
    for (const auto& t : cat.seamTypes) {
      if (!t.profile) continue;
      for (const auto& v : t.profile->variations)
        for (double ta : {1.0, 2.0, 4.0}) {
          const Sample s{ta * scale, ta * scale, 0.5, 5.0 * scale, 5.0 * scale};
          ProfileInputs in = inputsFor(s, t.sides == 2 ? 2 : 1);
          SideProfile sp;
          std::string why;
          if (buildSide(*t.profile, v, 0, in, sp, why)) continue;
          const std::string key = "it needs an allowance of at least ";
          const auto at = why.find(key);
          if (at == std::string::npos) continue;  // not a requirement, or one the allowance cannot meet
          INFO(describe(t, v, s) << ": " << why);
          const std::string reason = why.substr(0, why.find(" ("));
          const double least = std::stod(why.substr(at + key.size()));
          CHECK(least > in.width[0]);
          ++hinted;
          in.width[0] = least;
          std::string again;
          if (!buildSide(*t.profile, v, 0, in, sp, again)) CHECK(again.substr(0, again.find(" (")) != reason);
          in.width[0] = least * (1 - 2e-3);
          CHECK_FALSE(buildSide(*t.profile, v, 0, in, sp, again));
          CHECK(again.substr(0, again.find(" (")) == reason);
        }
    }
  CHECK(hinted >= 6);
}
