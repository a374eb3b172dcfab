#include "filter_trueseams.h"

#include <exception>
#include <string>

#include "core_bridge.h"
#include "meshlab_conversion.h"

namespace {

// Order of the "units" enum; the .mlx scripts store the index.
const trueseams::Unit kUnits[] = {trueseams::Unit::Millimetre, trueseams::Unit::Centimetre,
                                  trueseams::Unit::Metre};

trueseams::plugin::ProgressFn progressFrom(vcg::CallBackPos* cb) {
  if (!cb) return {};
  return [cb](int percent, const std::string& what) { cb(percent, what.c_str()); };
}

}  // namespace

FilterTrueSeamsPlugin::FilterTrueSeamsPlugin() {
  typeList << INSPECT_GARMENT << APPLY_PLAN;
  for (FilterIDType tt : types()) actionList << new QAction(filterName(tt), this);
}

QString FilterTrueSeamsPlugin::pluginName() const { return "FilterTrueSeams"; }

QString FilterTrueSeamsPlugin::filterName(FilterIDType filter) const {
  switch (filter) {
    case INSPECT_GARMENT: return "TrueSeams: Inspect garment";
    case APPLY_PLAN: return "TrueSeams: Apply construction plan";
    default: return QString();
  }
}

QString FilterTrueSeamsPlugin::filterInfo(FilterIDType filter) const {
  switch (filter) {
    case INSPECT_GARMENT:
      return "Reads the current mesh as a garment and reports what TrueSeams sees in it, as "
             "<tt>trueseams inspect</tt> does: the pieces (texture-coordinate islands: the sewing "
             "pattern is the per-wedge texture coordinates, the drape is the 3D mesh, welded at the "
             "seams), with their vertex and face counts, 2D and 3D areas and ratio and boundary "
             "loops, the seams (edges whose two faces use different texture coordinates), with their "
             "2D and 3D lengths and asymmetry, and every warning. Nothing is changed.<br>"
             "See: <i>Rodr&iacute;guez, Cirio</i>, <b>\"True Seams: Modeling Seams in Digital "
             "Garments\"</b>, ACM TOG 41(4), 2022.";
    case APPLY_PLAN:
      return "Runs a TrueSeams construction plan, as <tt>trueseams apply PLAN -o OUTDIR</tt> does: "
             "reads the plan (a <tt>trueseams/1</tt> JSON, see docs/plan-format.md) and the garment "
             "mesh it names, cuts each piece with its seam allowances, meshes the fabric finely near "
             "the seams and lifts it onto the draped garment. Writes <tt>fabric.ply</tt>, "
             "<tt>fabric.obj</tt> and <tt>report.json</tt> into the output folder and, if asked, "
             "adds the lifted fabric as a new layer (texture coordinates = the fabric's pattern, mm). "
             "The garment is read from the plan, not from the current layer.";
    default: return QString();
  }
}

MeshFilterInterface::FilterClass FilterTrueSeamsPlugin::getClass(QAction* action) {
  // MeshLab 2020.09 has a fixed set of filter menus and refuses Generic filters at load
  // time (PluginManager::loadPlugins), so there is no "TrueSeams" submenu: the filters
  // share the "TrueSeams:" name prefix instead, which also groups them in the search box.
  switch (ID(action)) {
    case INSPECT_GARMENT: return MeshFilterInterface::Measure;
    case APPLY_PLAN: return MeshFilterInterface::MeshCreation;  // it adds the fabric layer
    default: return MeshFilterInterface::Measure;
  }
}

MeshFilterInterface::FILTER_ARITY FilterTrueSeamsPlugin::filterArity(QAction* action) const {
  // Apply reads its garment from the plan: it needs no layer.
  return ID(action) == APPLY_PLAN ? NONE : SINGLE_MESH;
}

int FilterTrueSeamsPlugin::getPreConditions(QAction* action) const {
  // Texture coordinates are checked in applyFilter rather than here, so a mesh without
  // them gets a message saying why instead of a silently greyed-out menu entry.
  return ID(action) == APPLY_PLAN ? int(MeshModel::MM_NONE) : int(MeshModel::MM_FACENUMBER);
}

int FilterTrueSeamsPlugin::postCondition(QAction*) const { return MeshModel::MM_NONE; }

void FilterTrueSeamsPlugin::initParameterSet(QAction* action, MeshModel&, RichParameterList& parlst) {
  switch (ID(action)) {
    case INSPECT_GARMENT:
      parlst.addParam(RichEnum("units", 0, QStringList() << "mm" << "cm" << "m", "Units",
                               "The unit of the mesh coordinates and of the texture coordinates "
                               "(the pattern). Reports are in millimetres."));
      break;
    case APPLY_PLAN:
      parlst.addParam(RichOpenFile("plan", "", QStringList() << "*.json", "Plan",
                                   "The trueseams/1 construction plan (JSON). It names the garment "
                                   "mesh, its units and the seams to build."));
      parlst.addParam(RichString("outdir", "trueseams-out", "Output folder",
                                 "Where fabric.ply, fabric.obj and report.json are written (created "
                                 "if missing; relative to the working directory)."));
      parlst.addParam(RichBool("load_fabric", true, "Add the fabric as a layer",
                               "Show the lifted fabric as a new layer."));
      break;
    default: break;
  }
}

bool FilterTrueSeamsPlugin::fail(const QString& message) {
  errorMessage = "TrueSeams: " + message;
  Log(GLLogStream::SYSTEM, qUtf8Printable(errorMessage));
  return false;
}

bool FilterTrueSeamsPlugin::applyFilter(QAction* action, MeshDocument& md,
                                        const RichParameterList& parlst, vcg::CallBackPos* cb) {
  try {
    switch (ID(action)) {
      case INSPECT_GARMENT: return inspect(md, parlst, cb);
      case APPLY_PLAN: return apply(md, parlst, cb);
      default: return fail("unknown filter '" + action->text() + "'");
    }
  } catch (const std::exception& e) {
    return fail(QString("internal error (a TrueSeams bug): ") + e.what());
  } catch (...) {
    return fail("internal error (a TrueSeams bug): unknown exception");
  }
}

bool FilterTrueSeamsPlugin::inspect(MeshDocument& md, const RichParameterList& parlst,
                                    vcg::CallBackPos* cb) {
  MeshModel* mm = md.mm();
  if (!mm) return fail("no current mesh; open the garment (PLY with per-wedge texcoords) first");
  const int unitIndex = parlst.getEnum("units");
  if (unitIndex < 0 || unitIndex >= int(sizeof(kUnits) / sizeof(kUnits[0])))
    return fail("parameter 'units': expected 0 (mm), 1 (cm) or 2 (m), got " + QString::number(unitIndex));

  trueseams::plugin::MeshArrays arrays;
  const std::string convError = trueseams::plugin::meshArraysFromModel(*mm, arrays);
  if (!convError.empty()) return fail(QString::fromStdString(convError));

  const trueseams::plugin::BridgeResult r =
      trueseams::plugin::inspectMeshArrays(arrays, kUnits[unitIndex], progressFrom(cb));
  for (const std::string& line : r.lines)
    if (!line.empty()) Log(line);
  if (!r.status.ok()) return fail(QString::fromStdString(r.status.message));
  return true;
}

bool FilterTrueSeamsPlugin::apply(MeshDocument& md, const RichParameterList& parlst, vcg::CallBackPos* cb) {
  const std::string plan = parlst.getOpenFileName("plan").toStdString();
  const std::string outDir = parlst.getString("outdir").toStdString();
  const bool load = parlst.getBool("load_fabric");
  trueseams::plugin::MeshArrays fabric;
  const trueseams::plugin::BridgeResult r =
      trueseams::plugin::applyPlanFile(plan, outDir, load ? &fabric : nullptr, progressFrom(cb));
  for (const std::string& line : r.lines)
    if (!line.empty()) Log(line);
  if (!r.status.ok()) return fail(QString::fromStdString(r.status.message));
  if (load && !fabric.triangles.empty()) {
    MeshModel* layer = trueseams::plugin::addLayerFromArrays(md, fabric, "TrueSeams fabric");
    Log("added layer 'TrueSeams fabric': %d vertices, %d faces", layer->cm.vn, layer->cm.fn);
  }
  return true;
}
