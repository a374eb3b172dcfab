#pragma once
// The MeshLab side of every TrueSeams filter, shared by both adapters: it declares the
// parameters (filter_catalog.h) in MeshLab's RichParameter types, reads them back, converts
// layers (meshlab_conversion.h), calls the core bridge (core_bridge.h) and changes the
// document (new fabric layer, face selection). It is compiled once per MeshLab API, against
// that API's headers (MeshLab 2020.09: float, MeshFilterInterface; MeshLab 2025.07:
// double, FilterPlugin), so the adapters keep only what their interface differs in: how a
// log line is written and how a failure is reported. Nothing here throws.
#include <map>
#include <string>
#include <vector>

#include <cstring>  // wrap/callback.h uses strcpy without including it
#include <wrap/callback.h>

#include "filter_catalog.h"

class MeshDocument;
class RichParameterList;

namespace trueseams::plugin {

/// What a filter run did, for the adapter to report.
struct FilterRun {
  bool ok = false;
  std::string error;               ///< one line when !ok, "TrueSeams: ..."
  std::vector<std::string> log;    ///< log lines in order (also on failure)
  /// Figures for callers (PyMeshLab returns them as a dict): counts. Paths and reports go to
  /// the log only: PyMeshLab 2025.7 cannot return strings ("type QString still not
  /// supported for py::dict conversion").
  std::map<std::string, double> numbers;
};

/// Adds `id`'s parameters, with their defaults, to `params`.
void addFilterParameters(FilterId id, RichParameterList& params);

/// Runs filter `id` on `md` with `params`; progress through `cb` (may be null).
FilterRun runFilter(FilterId id, MeshDocument& md, const RichParameterList& params, vcg::CallBackPos* cb);

/// Which of kFilters `name` (menu name or Python name) is; false if none.
bool findFilter(const std::string& name, FilterId& id);

}  // namespace trueseams::plugin
