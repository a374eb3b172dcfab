#pragma once
// The TrueSeams filters for MeshLab 2025.07 and PyMeshLab 2025.7.post1 (FilterPlugin): a
// thin adapter. The filters themselves are filter_runner.h, shared with the MeshLab
// 2020.09 adapter; this class only maps them onto this interface: each filter has a
// Python name (trueseams_apply_plan, ...), a failure is an MLException carrying our
// one-line message (PyMeshLab raises it as pymeshlab.PyMeshLabException; MeshLab shows
// it), and a run's figures are returned as a dict. Nothing else may leave applyFilter.
#include <common/plugins/interfaces/filter_plugin.h>

class FilterTrueSeamsPlugin2025 : public QObject, public FilterPlugin {
  Q_OBJECT
  MESHLAB_PLUGIN_IID_EXPORTER(FILTER_PLUGIN_IID)
  Q_INTERFACES(FilterPlugin)

 public:
  FilterTrueSeamsPlugin2025();

  QString pluginName() const override;
  QString vendor() const override;
  QString filterName(ActionIDType filter) const override;
  QString pythonFilterName(ActionIDType filter) const override;
  QString filterInfo(ActionIDType filter) const override;
  FilterClass getClass(const QAction* action) const override;
  FilterArity filterArity(const QAction* action) const override;
  int getPreConditions(const QAction* action) const override;
  int postCondition(const QAction* action) const override;
  RichParameterList initParameterList(const QAction* action, const MeshModel& m) override;
  RichParameterList initParameterList(const QAction* action, const MeshDocument& md) override;
  std::map<std::string, QVariant> applyFilter(const QAction* action, const RichParameterList& params,
                                              MeshDocument& md, unsigned int& postConditionMask,
                                              vcg::CallBackPos* cb) override;
};
