#pragma once
// The TrueSeams filters for MeshLab 2020.09: a thin adapter over the core library.
// Parameters in, one core call (core_bridge.h), progress through MeshLab's callback,
// the report into MeshLab's log; on failure errorMessage is set, the message is also
// logged (meshlabserver prints the log but not errorMessage) and applyFilter returns
// false. Nothing here may throw into MeshLab.
#include <common/interfaces.h>

class FilterTrueSeamsPlugin : public QObject, public MeshFilterInterface {
  Q_OBJECT
  MESHLAB_PLUGIN_IID_EXPORTER(MESH_FILTER_INTERFACE_IID)
  Q_INTERFACES(MeshFilterInterface)

 public:
  enum { INSPECT_GARMENT, APPLY_PLAN };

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

 private:
  bool inspect(MeshDocument& md, const RichParameterList& parlst, vcg::CallBackPos* cb);
  bool apply(MeshDocument& md, const RichParameterList& parlst, vcg::CallBackPos* cb);
  /// Sets errorMessage, logs it, returns false.
  bool fail(const QString& message);
};
