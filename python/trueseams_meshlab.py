"""TrueSeams filters in PyMeshLab (MeshLab 2025.07, pymeshlab==2025.7.post1).

    import pymeshlab, trueseams_meshlab
    trueseams_meshlab.load()            # loads the plugin, binds the filters
    ms = pymeshlab.MeshSet()
    ms.trueseams_apply_plan(plan="skirt.json", outdir="out")

load() finds the plugin (libfilter_trueseams.so built for MeshLab 2025.07d, the
double-precision build the PyPI wheel carries) at, in order: its `plugin` argument, the
TRUESEAMS_MESHLAB_PLUGIN environment variable, the build tree beside this file
(build/plugin/meshlab-2025.07/). Each filter then is a MeshSet method named after its
Python name; failures raise pymeshlab.PyMeshLabException with TrueSeams' one-line message.
"""
import os

import pymeshlab

# The plugin's Python names (FilterPlugin::pythonFilterName, plugin/filter_catalog.cpp).
FILTERS = (
    "trueseams_inspect_garment",
    "trueseams_apply_plan",
    "trueseams_select_self_intersections",
    "trueseams_seam_cross_section",
)

# Parameters the plugin takes as text so that empty means "the plan's": numbers are passed
# as their text.
_TEXT_LENGTHS = {"trueseams_apply_plan": ("resolution", "thickness")}

_loaded = None


def default_plugin_path():
    """The plugin file load() uses when given none (it may not exist)."""
    env = os.environ.get("TRUESEAMS_MESHLAB_PLUGIN")
    if env:
        return os.path.abspath(env)
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.join(os.path.dirname(here), "build", "plugin", "meshlab-2025.07", "libfilter_trueseams.so")


def _method(name):
    base = pymeshlab.bind_function(name)
    lengths = _TEXT_LENGTHS.get(name, ())

    def method(self, **params):
        for key in lengths:
            value = params.get(key)
            if value is not None and not isinstance(value, str):
                params[key] = repr(float(value))
        return base(self, **params)

    method.__name__ = name
    method.__doc__ = "TrueSeams filter %r (see plugin/README.md); returns the filter's figures as a dict." % name
    return method


def load(plugin=None):
    """Loads the TrueSeams plugin into PyMeshLab (once) and binds its filters as MeshSet
    methods. Returns the plugin's path. Raises FileNotFoundError when there is no plugin
    file, pymeshlab.PyMeshLabException when MeshLab refuses it (e.g. built for another
    precision or version)."""
    global _loaded
    path = os.path.abspath(plugin) if plugin else default_plugin_path()
    if _loaded is not None:
        if path != _loaded:
            raise RuntimeError("TrueSeams plugin already loaded from %s" % _loaded)
        return _loaded
    if not os.path.isfile(path):
        raise FileNotFoundError(
            "TrueSeams MeshLab 2025.07 plugin not found at %s: build it (cmake, target filter_trueseams_2025) "
            "or set TRUESEAMS_MESHLAB_PLUGIN" % path)
    pymeshlab.load_plugin(path)
    for name in FILTERS:
        setattr(pymeshlab.MeshSet, name, _method(name))
    _loaded = path
    return path
