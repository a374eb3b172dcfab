#include "filter_runner.h"

#ifdef TRUESEAMS_MESHLAB_2025
#include <common/ml_document/mesh_document.h>
#else
#include <common/meshmodel.h>
#endif

#include <cstring>
#include <exception>

#include "core_bridge.h"
#include "meshlab_conversion.h"

#ifdef TRUESEAMS_MESHLAB_2025
#include <common/parameters/rich_parameter_list.h>
// MeshLab 2025.07 renamed two parameter types.
using RichOpenFileParam = RichFileOpen;
using RichPointParam = RichPosition;
#else
using RichOpenFileParam = RichOpenFile;
using RichPointParam = RichPoint3f;
#endif

namespace trueseams::plugin {
namespace {

QString q(const char* s) { return QString::fromUtf8(s); }

template <size_t N>
QStringList choices(const std::array<const char*, N>& names) {
  QStringList list;
  for (const char* n : names) list << q(n);
  return list;
}

ProgressFn progressFrom(vcg::CallBackPos* cb) {
  if (!cb) return {};
  return [cb](int percent, const std::string& what) { cb(percent, what.c_str()); };
}

// Copies a bridge result into the run: log lines always, the message on failure.
bool take(FilterRun& run, const BridgeResult& r) {
  for (const std::string& line : r.lines)
    if (!line.empty()) run.log.push_back(line);
  if (!r.status.ok()) {
    run.error = "TrueSeams: " + r.status.message;
    return false;
  }
  return true;
}

bool fail(FilterRun& run, const std::string& message) {
  run.error = "TrueSeams: " + message;
  return false;
}

// The current layer as arrays; false (and run.error) when there is none or it is unusable.
bool currentLayer(FilterRun& run, MeshDocument& md, LayerNeeds needs, MeshArrays& arrays) {
  MeshModel* mm = md.mm();
  if (!mm)
    return fail(run, needs == LayerNeeds::Texcoords
                         ? "no current mesh; open the garment (PLY with per-wedge texcoords) first"
                         : "no current mesh; open or select the layer to work on first");
  const std::string err = meshArraysFromModel(*mm, arrays, needs);
  if (!err.empty()) return fail(run, err);
  return true;
}

template <size_t N>
bool enumChoice(FilterRun& run, const RichParameterList& params, const ParamText& p,
                const std::array<const char*, N>& names, int& index) {
  index = params.getEnum(q(p.name));
  if (index >= 0 && index < int(N)) return true;
  std::string allowed;
  for (size_t i = 0; i < N; ++i) allowed += (i ? ", " : "") + std::to_string(i) + " (" + names[i] + ")";
  return fail(run, std::string("parameter '") + p.name + "': expected " + allowed + ", got " + std::to_string(index));
}

bool inspect(FilterRun& run, MeshDocument& md, const RichParameterList& params, vcg::CallBackPos* cb) {
  int unit = 0, layout = 0;
  if (!enumChoice(run, params, param::kUnits, kUnitNames, unit)) return false;
  if (!enumChoice(run, params, param::kLayout, kLayoutNames, layout)) return false;
  const std::string plan = params.getOpenFileName(q(param::kInspectPlan.name)).toStdString();
  MeshArrays arrays;
  if (!plan.empty()) {
    // The plan's garment file gives the pattern; the layer only its positions.
    if (!currentLayer(run, md, LayerNeeds::Geometry, arrays)) return false;
    return take(run, inspectLayerWithPlan(arrays, plan, progressFrom(cb)));
  }
  if (!currentLayer(run, md, LayerNeeds::Texcoords, arrays)) return false;
  const BridgeResult r = inspectMeshArrays(arrays, kUnitChoices[size_t(unit)], kLayoutChoices[size_t(layout)], progressFrom(cb));
  return take(run, r);
}

/// Adds `arrays` as a layer named `name`, logs its size and returns it as <key>_vertices
/// and <key>_faces or <key>_edges.
void addLayer(FilterRun& run, MeshDocument& md, const MeshArrays& arrays, const std::string& name, const std::string& key,
              const std::string& meaning) {
  MeshModel* layer = addLayerFromArrays(md, arrays, name);
  const bool edges = !arrays.edges.empty();
  const int elements = edges ? layer->cm.en : layer->cm.fn;
  run.log.push_back("added layer '" + name + "': " + std::to_string(layer->cm.vn) + " vertices, " + std::to_string(elements) +
                    (edges ? " edges (" : " faces (") + meaning + ")");
  run.numbers[key + "_vertices"] = double(layer->cm.vn);
  run.numbers[key + (edges ? "_edges" : "_faces")] = double(elements);
}

bool apply(FilterRun& run, MeshDocument& md, const RichParameterList& params, vcg::CallBackPos* cb) {
  ApplyRequest request;
  request.planPath = params.getOpenFileName(q(param::kPlan.name)).toStdString();
  request.outDir = params.getString(q(param::kOutDir.name)).toStdString();
  request.resolution = params.getString(q(param::kResolution.name)).toStdString();
  request.thickness = params.getString(q(param::kThickness.name)).toStdString();
  MeshArrays drape;
  if (params.getBool(q(param::kUseCurrentLayer.name))) {
    if (!currentLayer(run, md, LayerNeeds::Geometry, drape)) return false;
    request.drape = &drape;
  }
  request.stitches = params.getBool(q(param::kStitches.name));
  request.reuse2D = params.getBool(q(param::kReuse2D.name));
  request.cacheFile = params.getString(q(param::kCacheFile.name)).toStdString();
  const bool load = params.getBool(q(param::kLoadFabric.name));
  ApplyOutcome outcome;
  if (!take(run, applyPlan(request, &outcome, progressFrom(cb)))) return false;
  run.numbers["pieces"] = double(outcome.pieces);
  run.numbers["fabric_nodes"] = double(outcome.nodes);
  // Threads first, so that the fabric (what the other filters work on) is the current layer.
  if (load && !outcome.threads.edges.empty())
    addLayer(run, md, outcome.threads, outcome.threadsLayerName, "threads_layer", "vertex colour = thread colour");
  if (load && !outcome.fabric.triangles.empty())
    addLayer(run, md, outcome.fabric, outcome.layerName, "layer", "vertex quality = piece, face quality = layer index");
  return true;
}

bool select(FilterRun& run, MeshDocument& md, const RichParameterList& params, vcg::CallBackPos* cb) {
  MeshArrays arrays;
  if (!currentLayer(run, md, LayerNeeds::Geometry, arrays)) return false;
  SelectionRequest request;
  request.clearance = double(params.getFloat(q(param::kClearance.name)));
  SelectionOutcome outcome;
  if (!take(run, selectSelfIntersections(arrays, request, outcome, progressFrom(cb)))) return false;
  selectFaces(*md.mm(), arrays.faceIndex, outcome.selected);
  run.numbers["selected_faces"] = double(outcome.selectedFaces);
  run.numbers["intersecting_pairs"] = double(outcome.intersectingPairs);
  run.numbers["intersecting_pairs_between_components"] = double(outcome.intersectingPairsBetweenComponents);
  run.numbers["near_contact_pairs"] = double(outcome.nearContactPairs);
  run.numbers["components"] = double(outcome.components);
  return true;
}

bool section(FilterRun& run, MeshDocument& md, const RichParameterList& params, vcg::CallBackPos* cb) {
  MeshArrays arrays;
  if (!currentLayer(run, md, LayerNeeds::Geometry, arrays)) return false;
  SectionRequest request;
  const auto p = params.getPoint3m(q(param::kPoint.name));
  request.point = {double(p[0]), double(p[1]), double(p[2])};
  request.atWorstIntersection = params.getBool(q(param::kAtWorst.name));
  request.radius = double(params.getFloat(q(param::kRadius.name)));
  request.thickness = double(params.getFloat(q(param::kSectionThickness.name)));
  request.outDir = params.getString(q(param::kOutDir.name)).toStdString();
  std::string picture;  // logged by the bridge
  return take(run, drawCrossSection(arrays, request, picture, progressFrom(cb)));
}

}  // namespace

bool findFilter(const std::string& name, FilterId& id) {
  for (FilterId f : kFilters)
    if (name == filterText(f).name || name == filterText(f).pythonName) {
      id = f;
      return true;
    }
  return false;
}

void addFilterParameters(FilterId id, RichParameterList& params) {
  using namespace param;
  switch (id) {
    case FilterId::InspectGarment:
      params.addParam(RichEnum(q(kUnits.name), 0, choices(kUnitNames), q(kUnits.label), q(kUnits.tooltip)));
      params.addParam(RichEnum(q(kLayout.name), 0, choices(kLayoutNames), q(kLayout.label), q(kLayout.tooltip)));
      params.addParam(RichOpenFileParam(q(kInspectPlan.name), "", QStringList() << "*.json", q(kInspectPlan.label),
                                        q(kInspectPlan.tooltip)));
      break;
    case FilterId::ApplyPlan:
      params.addParam(RichOpenFileParam(q(kPlan.name), "", QStringList() << "*.json", q(kPlan.label), q(kPlan.tooltip)));
      params.addParam(RichString(q(kOutDir.name), q(kDefaultOutDir), q(kOutDir.label), q(kOutDir.tooltip)));
      params.addParam(RichString(q(kResolution.name), "", q(kResolution.label), q(kResolution.tooltip)));
      params.addParam(RichString(q(kThickness.name), "", q(kThickness.label), q(kThickness.tooltip)));
      params.addParam(RichBool(q(kUseCurrentLayer.name), false, q(kUseCurrentLayer.label), q(kUseCurrentLayer.tooltip)));
      params.addParam(RichBool(q(kStitches.name), true, q(kStitches.label), q(kStitches.tooltip)));
      params.addParam(RichBool(q(kReuse2D.name), false, q(kReuse2D.label), q(kReuse2D.tooltip)));
      params.addParam(RichString(q(kCacheFile.name), "", q(kCacheFile.label), q(kCacheFile.tooltip)));
      params.addParam(RichBool(q(kLoadFabric.name), true, q(kLoadFabric.label), q(kLoadFabric.tooltip)));
      break;
    case FilterId::SelectSelfIntersections:
      params.addParam(RichFloat(q(kClearance.name), Scalarm(kDefaultClearance), q(kClearance.label), q(kClearance.tooltip)));
      break;
    case FilterId::SeamCrossSection:
      params.addParam(RichPointParam(q(kPoint.name), Point3m(0, 0, 0), q(kPoint.label), q(kPoint.tooltip)));
      params.addParam(RichBool(q(kAtWorst.name), false, q(kAtWorst.label), q(kAtWorst.tooltip)));
      params.addParam(RichFloat(q(kRadius.name), Scalarm(kDefaultSectionRadius), q(kRadius.label), q(kRadius.tooltip)));
      params.addParam(RichFloat(q(kSectionThickness.name), Scalarm(kDefaultSectionThickness), q(kSectionThickness.label),
                                q(kSectionThickness.tooltip)));
      params.addParam(RichString(q(kOutDir.name), q(kDefaultOutDir), q(kOutDir.label), q(kOutDir.tooltip)));
      break;
  }
}

FilterRun runFilter(FilterId id, MeshDocument& md, const RichParameterList& params, vcg::CallBackPos* cb) {
  FilterRun run;
  try {
    switch (id) {
      case FilterId::InspectGarment: run.ok = inspect(run, md, params, cb); break;
      case FilterId::ApplyPlan: run.ok = apply(run, md, params, cb); break;
      case FilterId::SelectSelfIntersections: run.ok = select(run, md, params, cb); break;
      case FilterId::SeamCrossSection: run.ok = section(run, md, params, cb); break;
    }
  } catch (const std::exception& e) {
    // Includes MeshLab's own exceptions (a parameter missing from an old .mlx script).
    run.ok = fail(run, std::string("internal error (a TrueSeams bug): ") + e.what());
  } catch (...) {
    run.ok = fail(run, "internal error (a TrueSeams bug): unknown exception");
  }
  return run;
}

}  // namespace trueseams::plugin
