#include "filter_trueseams_2025.h"

#include <common/mlexception.h>

#include "filter_runner.h"

namespace ts = trueseams::plugin;

namespace {

// MeshLabPlugin::ActionIDType is an int.
bool known(int id) { return id >= 0 && id < int(ts::kFilters.size()); }

ts::FilterId filterOf(int id) { return static_cast<ts::FilterId>(id); }

}  // namespace

FilterTrueSeamsPlugin2025::FilterTrueSeamsPlugin2025() {
  for (ts::FilterId f : ts::kFilters) typeList.push_back(static_cast<ActionIDType>(f));
  for (ActionIDType tt : types()) actionList.push_back(new QAction(filterName(tt), this));
}

QString FilterTrueSeamsPlugin2025::pluginName() const { return "FilterTrueSeams"; }

QString FilterTrueSeamsPlugin2025::vendor() const { return "TrueSeams"; }

QString FilterTrueSeamsPlugin2025::filterName(ActionIDType filter) const {
  return known(filter) ? QString(ts::filterText(filterOf(filter)).name) : QString();
}

QString FilterTrueSeamsPlugin2025::pythonFilterName(ActionIDType filter) const {
  return known(filter) ? QString(ts::filterText(filterOf(filter)).pythonName) : QString();
}

QString FilterTrueSeamsPlugin2025::filterInfo(ActionIDType filter) const {
  return known(filter) ? QString(ts::filterText(filterOf(filter)).info) : QString();
}

FilterPlugin::FilterClass FilterTrueSeamsPlugin2025::getClass(const QAction* action) const {
  // MeshLab's loader refuses Generic filters, as 2020.09 did.
  switch (filterOf(ID(action))) {
    case ts::FilterId::ApplyPlan: return FilterPlugin::MeshCreation;
    case ts::FilterId::SelectSelfIntersections: return FilterPlugin::Selection;
    default: return FilterPlugin::Measure;
  }
}

FilterPlugin::FilterArity FilterTrueSeamsPlugin2025::filterArity(const QAction* action) const {
  // Apply reads its garment from the plan: it needs no layer (unless asked to use one).
  return filterOf(ID(action)) == ts::FilterId::ApplyPlan ? NONE : SINGLE_MESH;
}

int FilterTrueSeamsPlugin2025::getPreConditions(const QAction* action) const {
  return filterOf(ID(action)) == ts::FilterId::ApplyPlan ? int(MeshModel::MM_NONE) : int(MeshModel::MM_FACENUMBER);
}

int FilterTrueSeamsPlugin2025::postCondition(const QAction* action) const {
  return filterOf(ID(action)) == ts::FilterId::SelectSelfIntersections ? int(MeshModel::MM_FACEFLAGSELECT)
                                                                        : int(MeshModel::MM_NONE);
}

RichParameterList FilterTrueSeamsPlugin2025::initParameterList(const QAction* action, const MeshModel&) {
  RichParameterList params;
  if (known(ID(action))) ts::addFilterParameters(filterOf(ID(action)), params);
  return params;
}

RichParameterList FilterTrueSeamsPlugin2025::initParameterList(const QAction* action, const MeshDocument&) {
  // Not the base class's: it dereferences the current mesh, and Apply needs none.
  RichParameterList params;
  if (known(ID(action))) ts::addFilterParameters(filterOf(ID(action)), params);
  return params;
}

std::map<std::string, QVariant> FilterTrueSeamsPlugin2025::applyFilter(const QAction* action,
                                                                       const RichParameterList& params,
                                                                       MeshDocument& md,
                                                                       unsigned int& postConditionMask,
                                                                       vcg::CallBackPos* cb) {
  const int id = ID(action);
  if (!known(id)) throw MLException("TrueSeams: unknown filter '" + action->text() + "'");
  const ts::FilterRun run = ts::runFilter(filterOf(id), md, params, cb);
  for (const std::string& line : run.log) log(line);
  // PyMeshLab turns this into pymeshlab.PyMeshLabException(message); MeshLab shows it.
  if (!run.ok) throw MLException(QString::fromStdString(run.error));
  postConditionMask = static_cast<unsigned int>(postCondition(action));
  std::map<std::string, QVariant> values;
  for (const auto& [key, value] : run.numbers) values[key] = QVariant(value);
  return values;
}

MESHLAB_PLUGIN_NAME_EXPORTER(FilterTrueSeamsPlugin2025)
