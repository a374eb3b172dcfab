#pragma once
// The TrueSeams filters for MeshLab 2020.09 (MeshFilterInterface): a thin adapter. The
// filters themselves (parameters, conversion, core calls) are filter_runner.h, shared with
// the MeshLab 2025.07 adapter; this class only maps them onto this interface: failures
// set errorMessage and are also logged (meshlabserver prints the log but not
// errorMessage), and applyFilter returns false. Nothing here may throw into MeshLab.
#include <common/interfaces.h>

class FilterTrueSeamsPlugin : public QObject, public MeshFilterInterface {
  Q_OBJECT
  MESHLAB_PLUGIN_IID_EXPORTER(MESH_FILTER_INTERFACE_IID)
  Q_INTERFACES(MeshFilterInterface)

 public:
  /// Action ids: the values of trueseams::plugin::FilterId.
  enum { INSPECT_GARMENT, APPLY_PLAN, SELECT_SELF_INTERSECTIONS, SEAM_CROSS_SECTION };

  FilterTrueSeamsPlugin();

  QString pluginName() const override;
  QString filterName(FilterIDType filter) const override;
  QString filterInfo(FilterIDType filter) const override;
  FilterClass getClass(QAction* action) override;
  FILTER_ARITY filterArity(QAction* action) const override;
  int getPreConditions(QAction* action) const override;
  int postCondition(QAction* action) const override;
  using MeshFilterInterface::initParameterSet;  // keep the MeshDocument overload visible
  void initParameterSet(QAction* action, MeshModel& m, RichParameterList& parlst) override;
  bool applyFilter(QAction* action, MeshDocument& md, const RichParameterList& parlst,
                   vcg::CallBackPos* cb) override;
};
