#include "filter_trueseams.h"

#include "filter_runner.h"

namespace ts = trueseams::plugin;

namespace {

bool known(int id) { return id >= 0 && id < int(ts::kFilters.size()); }

}  // namespace

FilterTrueSeamsPlugin::FilterTrueSeamsPlugin() {
  for (ts::FilterId f : ts::kFilters) typeList << static_cast<int>(f);
  for (FilterIDType tt : types()) actionList << new QAction(filterName(tt), this);
}

QString FilterTrueSeamsPlugin::pluginName() const { return "FilterTrueSeams"; }

QString FilterTrueSeamsPlugin::filterName(FilterIDType filter) const {
  return known(filter) ? QString(ts::filterText(ts::FilterId(filter)).name) : QString();
}

QString FilterTrueSeamsPlugin::filterInfo(FilterIDType filter) const {
  return known(filter) ? QString(ts::filterText(ts::FilterId(filter)).info) : QString();
}

MeshFilterInterface::FilterClass FilterTrueSeamsPlugin::getClass(QAction* action) {
  // MeshLab 2020.09 has a fixed set of filter menus and refuses Generic filters at load
  // time (PluginManager::loadPlugins), so there is no "TrueSeams" submenu: the filters
  // share the "TrueSeams:" name prefix instead, which also groups them in the search box.
  switch (ID(action)) {
    case APPLY_PLAN: return MeshFilterInterface::MeshCreation;  // it adds the fabric layer
    case SELECT_SELF_INTERSECTIONS: return MeshFilterInterface::Selection;
    default: return MeshFilterInterface::Measure;
  }
}

MeshFilterInterface::FILTER_ARITY FilterTrueSeamsPlugin::filterArity(QAction* action) const {
  // Apply reads its garment from the plan: it needs no layer (unless asked to use one).
  return ID(action) == APPLY_PLAN ? NONE : SINGLE_MESH;
}

int FilterTrueSeamsPlugin::getPreConditions(QAction* action) const {
  // Texture coordinates are checked when the filter runs rather than here, so a mesh
  // without them gets a message saying why instead of a silently greyed-out menu entry.
  return ID(action) == APPLY_PLAN ? int(MeshModel::MM_NONE) : int(MeshModel::MM_FACENUMBER);
}

int FilterTrueSeamsPlugin::postCondition(QAction* action) const {
  return ID(action) == SELECT_SELF_INTERSECTIONS ? int(MeshModel::MM_FACEFLAGSELECT) : int(MeshModel::MM_NONE);
}

void FilterTrueSeamsPlugin::initParameterSet(QAction* action, MeshModel&, RichParameterList& parlst) {
  if (known(ID(action))) ts::addFilterParameters(ts::FilterId(ID(action)), parlst);
}

bool FilterTrueSeamsPlugin::applyFilter(QAction* action, MeshDocument& md, const RichParameterList& parlst,
                                        vcg::CallBackPos* cb) {
  ts::FilterRun run;
  if (known(ID(action))) run = ts::runFilter(ts::FilterId(ID(action)), md, parlst, cb);
  else run.error = "TrueSeams: unknown filter '" + action->text().toStdString() + "'";
  for (const std::string& line : run.log) Log(line);
  if (run.ok) return true;
  errorMessage = QString::fromStdString(run.error);
  Log(GLLogStream::SYSTEM, run.error);
  return false;
}
