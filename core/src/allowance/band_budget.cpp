#include "trueseams/allowance/band_budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace trueseams {
namespace {

/// The bands of one JSON path (one listed operation, or all default seams).
struct Group {
  std::string path;
  double area = 0, length = 0;
  double inside = 0, outside = 0;  // widest captures, mm
  double allowance = 0;            // widest allowance, mm
  bool fold = false;
  size_t operations = 0;
};

std::string millions(double n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g M", n / 1e6);
  return buf;
}

}  // namespace

BandBudget estimateBandBudget(const AllowancePlan& cut, const ResolvedPlan& plan, double resolution, double maxNodes) {
  BandBudget out;
  const double perArea = 2.0 / (std::sqrt(3.0) * resolution * resolution);
  std::map<std::string, Group> groups;
  std::map<std::string, std::vector<int>> seen;
  for (const auto& piece : cut.pieces)
    for (const auto& b : piece.bands) {
      if (b.operation < 0 || b.operation >= static_cast<int>(plan.operations.size())) continue;
      const Operation& op = plan.operations[b.operation].op;
      double length = 0;
      for (size_t i = 0; i + 1 < b.seamLine.size(); ++i) length += (b.seamLine[i + 1] - b.seamLine[i]).norm();
      Group& g = groups[op.jsonPath];
      g.path = op.jsonPath;
      g.area += length * (b.captureInside + b.captureOutside);
      g.length += length;
      g.inside = std::max(g.inside, b.captureInside);
      g.outside = std::max(g.outside, b.captureOutside);
      g.fold = op.kind == OperationKind::PieceFold;
      if (!g.fold) g.allowance = std::max({g.allowance, op.allowance[0], op.kind == OperationKind::Seam ? op.allowance[1] : 0.0});
      auto& ops = seen[op.jsonPath];
      if (std::find(ops.begin(), ops.end(), b.operation) == ops.end()) ops.push_back(b.operation);
      g.operations = ops.size();
      out.bandArea += length * (b.captureInside + b.captureOutside);
      out.bandLength += length;
    }
  out.nodes = out.bandArea * perArea;
  out.overBudget = maxNodes > 0 && out.nodes > maxNodes;

  // Nodes saved if a group's bands were as wide as a usual seam's.
  auto saving = [&](const Group& g) {
    return g.length > 0 ? std::max(0.0, g.area - g.length * kUsualBandWidth) * perArea : 0.0;
  };
  const Group* cause = nullptr;
  for (const auto& [path, g] : groups) {
    if (out.overBudget) {
      if (out.nodes - saving(g) <= maxNodes && (!cause || saving(g) > saving(*cause))) cause = &g;
    } else if (!cause || g.area > cause->area) {
      cause = &g;
    }
  }

  char buf[512];
  std::string tail;
  if (out.overBudget) {
    std::snprintf(buf, sizeof buf, ", over the budget of %s (about 1.3 KiB of memory each)", millions(maxNodes).c_str());
    tail = buf;
  }
  std::snprintf(buf, sizeof buf, "about %s fabric nodes at resolution %g mm", millions(out.nodes).c_str(), resolution);
  const std::string estimate = buf;
  if (!cause) {
    out.where = "/resolution";
    std::snprintf(buf, sizeof buf, "resolution %g mm would make %s fabric nodes in the seam bands (%.4g m of seam lines, "
                  "bands %.3g mm wide on average)", resolution, millions(out.nodes).c_str(), out.bandLength / 1000,
                  out.bandLength > 0 ? out.bandArea / out.bandLength : 0.0);
    out.message = buf + tail + (out.overBudget ? "; use a coarser resolution or a larger budget (--max-nodes)" : "");
    return out;
  }
  const Group& g = *cause;
  const std::string what = g.fold ? "fold" : g.operations > 1 ? std::to_string(g.operations) + " seams" : "operation";
  // Seam types capture about as deep as their allowances fold (fold/capture_widths.h):
  // an allowance that is most of the band width is its cause.
  if (!g.fold && g.allowance >= 0.8 * g.inside && g.allowance > kUsualBandWidth / 2) {
    out.where = g.path + "/allowance";
    std::snprintf(buf, sizeof buf, "an allowance of %g mm makes the bands of %s %.3g mm wide (%g mm into the allowance, "
                  "%g mm into the piece), %.4g m long: %s", g.allowance, what == "operation" ? "this operation" : what.c_str(),
                  g.area / g.length, g.outside, g.inside, g.length / 1000, estimate.c_str());
    out.message = buf + tail + (out.overBudget ? "; use a smaller allowance (10 mm is usual), a coarser resolution or a "
                                                 "larger budget (--max-nodes)" : "");
  } else if (out.overBudget || g.area > g.length * kUsualBandWidth) {
    out.where = g.path;
    std::snprintf(buf, sizeof buf, "the %s bands of %s reach %g mm into the piece and %g mm beyond the line, %.4g m long: %s",
                  g.fold ? "fold" : "capture", what == "operation" ? "this operation" : what.c_str(), g.inside, g.outside,
                  g.length / 1000, estimate.c_str());
    out.message = buf + tail + (out.overBudget ? "; use narrower bands, a coarser resolution or a larger budget (--max-nodes)" : "");
  } else {
    out.where = "/resolution";
    std::snprintf(buf, sizeof buf, "resolution %g mm would make %s fabric nodes in the seam bands, the most in %s",
                  resolution, millions(out.nodes).c_str(), g.path.c_str());
    out.message = buf;
  }
  return out;
}

}  // namespace trueseams
