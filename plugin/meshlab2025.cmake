# MeshLab 2025.07 / PyMeshLab 2025.7.post1 plugin (filter_trueseams_2025), included by
# plugin/CMakeLists.txt after the bridge. Built by default when both are found:
#  - the SDK headers (MeshLab src/common + VCGLib at the commits the PyMeshLab wheel builds,
#    ../shared/third_party/meshlab-2025.07-sdk/README.md): TRUESEAMS_MESHLAB2025_SDK;
#  - the PyMeshLab wheel's libmeshlab-common.so, found through the project venv's Python
#    (scripts/setup.sh makes .venv and installs pymeshlab==2025.7.post1 there):
#    TRUESEAMS_PYTHON, or TRUESEAMS_MESHLAB2025_COMMON_LIBRARY directly.
# Missing either, it is skipped and configuring says why (the 2020.09 plugin is the one
# the product requires; this one needs a Python environment the user chooses).
#
# Precision: the wheel is MeshLab's double build ("2025.07d"); MeshLab's loader refuses a
# plugin stamped with another precision or version (PluginManager::checkPlugin), so the
# stamp follows TRUESEAMS_MESHLAB2025_SCALAR. A float build (for the standard MeshLab
# 2025.07 GUI) needs a float libmeshlab-common.so given as
# TRUESEAMS_MESHLAB2025_COMMON_LIBRARY: the wheel's does not link with it.

# Option TRUESEAMS_BUILD_PLUGIN_2025 (top-level CMakeLists.txt).
set(TRUESEAMS_MESHLAB2025_SDK "${PROJECT_SOURCE_DIR}/../shared/third_party/meshlab-2025.07-sdk" CACHE PATH
  "MeshLab 2025.07 plugin SDK: a folder with meshlab/src/common and vcglib/ (the two repositories at the \
commits in its README)")
set(TRUESEAMS_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH
  "Python of the environment that has pymeshlab==2025.7.post1 (scripts/setup.sh makes .venv)")
set(TRUESEAMS_MESHLAB2025_SCALAR "double" CACHE STRING
  "MESHLAB_SCALAR of the libmeshlab-common.so linked: double (PyMeshLab wheel, MeshLab2025.07d) or float (standard MeshLab 2025.07 GUI)")
set_property(CACHE TRUESEAMS_MESHLAB2025_SCALAR PROPERTY STRINGS double float)

set(_ts_2025_reason "")
if(NOT TRUESEAMS_BUILD_PLUGIN_2025)
  set(_ts_2025_reason "TRUESEAMS_BUILD_PLUGIN_2025=OFF")
elseif(NOT EXISTS "${TRUESEAMS_MESHLAB2025_SDK}/meshlab/src/common/plugins/interfaces/filter_plugin.h"
       OR NOT EXISTS "${TRUESEAMS_MESHLAB2025_SDK}/vcglib/vcg/complex/complex.h")
  set(_ts_2025_reason "no SDK headers at TRUESEAMS_MESHLAB2025_SDK='${TRUESEAMS_MESHLAB2025_SDK}' (expected \
meshlab/src/common/plugins/interfaces/filter_plugin.h and vcglib/, see plugin/README.md)")
endif()

# The wheel's library, through the venv's Python (no import: find_spec does not load Qt).
if(NOT _ts_2025_reason AND NOT TRUESEAMS_MESHLAB2025_COMMON_LIBRARY)
  if(NOT EXISTS "${TRUESEAMS_PYTHON}")
    set(_ts_2025_reason "no Python at TRUESEAMS_PYTHON='${TRUESEAMS_PYTHON}' (run scripts/setup.sh, which makes .venv \
with pymeshlab==2025.7.post1, or pass -DTRUESEAMS_MESHLAB2025_COMMON_LIBRARY=<libmeshlab-common.so>)")
  else()
    execute_process(
      COMMAND "${TRUESEAMS_PYTHON}" -c
        "import importlib.util as u, importlib.metadata as m, os; s = u.find_spec('pymeshlab'); print(os.path.join(s.submodule_search_locations[0], 'lib') + ';' + m.version('pymeshlab'))"
      OUTPUT_VARIABLE _ts_pml OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _ts_pml_rc)
    list(LENGTH _ts_pml _ts_pml_n)
    if(NOT _ts_pml_rc EQUAL 0 OR NOT _ts_pml_n EQUAL 2)
      set(_ts_2025_reason "pymeshlab is not installed for ${TRUESEAMS_PYTHON} (run scripts/setup.sh)")
    else()
      list(GET _ts_pml 0 _ts_pml_lib)
      list(GET _ts_pml 1 _ts_pml_version)
      if(NOT _ts_pml_version STREQUAL "2025.7.post1")
        set(_ts_2025_reason "${TRUESEAMS_PYTHON} has pymeshlab ${_ts_pml_version}; the SDK is for 2025.7.post1 \
(scripts/setup.sh pins it)")
      elseif(NOT EXISTS "${_ts_pml_lib}/libmeshlab-common.so")
        set(_ts_2025_reason "no libmeshlab-common.so in ${_ts_pml_lib}")
      else()
        set(TRUESEAMS_MESHLAB2025_COMMON_LIBRARY "${_ts_pml_lib}/libmeshlab-common.so" CACHE FILEPATH
          "libmeshlab-common.so of MeshLab 2025.07 (default: the PyMeshLab wheel's)")
      endif()
    endif()
  endif()
endif()

if(_ts_2025_reason)
  list(APPEND _ts_plugins_skipped "MeshLab 2025.07 / PyMeshLab: ${_ts_2025_reason}")
  set(TRUESEAMS_HAVE_PLUGIN_2025 OFF)
else()
  set(TRUESEAMS_HAVE_PLUGIN_2025 ON)
  get_filename_component(_ts_2025_libdir "${TRUESEAMS_MESHLAB2025_COMMON_LIBRARY}" DIRECTORY)
  if(TRUESEAMS_MESHLAB2025_SCALAR STREQUAL "double")
    set(_ts_2025_version "2025.07d")
  else()
    set(_ts_2025_version "2025.07")
  endif()
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(Qt5 5.9 REQUIRED COMPONENTS Core Gui Widgets OpenGL Xml)
  # Same sources as the 2020.09 adapter's MeshLab side, compiled against the 2025 API.
  add_library(filter_trueseams_2025 MODULE
    filter_trueseams_2025.cpp filter_trueseams_2025.h
    filter_runner.cpp filter_runner.h
    meshlab_conversion.cpp meshlab_conversion.h)
  set_target_properties(filter_trueseams_2025 PROPERTIES
    AUTOMOC ON
    OUTPUT_NAME filter_trueseams
    # The wheel's lib/ holds Qt too: no RPATH at all (see the link options).
    SKIP_BUILD_RPATH ON
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/meshlab-2025.07
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(filter_trueseams_2025 SYSTEM PRIVATE
    ${TRUESEAMS_MESHLAB2025_SDK}/meshlab/src ${TRUESEAMS_MESHLAB2025_SDK}/vcglib)
  # common/globals.h refuses to compile without both; the loader compares the stamp.
  target_compile_definitions(filter_trueseams_2025 PRIVATE
    TRUESEAMS_MESHLAB_2025 MESHLAB_VERSION=${_ts_2025_version}
    MESHLAB_SCALAR=${TRUESEAMS_MESHLAB2025_SCALAR} QT_NO_DEBUG)
  target_compile_options(filter_trueseams_2025 PRIVATE -Wall -Wextra -Wno-unused-parameter)
  target_link_libraries(filter_trueseams_2025 PRIVATE
    trueseams_meshlab_bridge Eigen3::Eigen "${TRUESEAMS_MESHLAB2025_COMMON_LIBRARY}"
    Qt5::Core Qt5::Gui Qt5::Widgets Qt5::OpenGL Qt5::Xml)
  # No RPATH to the wheel: PyMeshLab has loaded its libmeshlab-common.so before any plugin.
  target_link_options(filter_trueseams_2025 PRIVATE
    "LINKER:--exclude-libs,ALL" "LINKER:--no-undefined" "LINKER:-rpath-link,${_ts_2025_libdir}")
  list(APPEND _ts_plugins_built
    "MeshLab ${_ts_2025_version} (filter_trueseams_2025: PyMeshLab / MeshLab 2025.07, MESHLAB_SCALAR=${TRUESEAMS_MESHLAB2025_SCALAR}, \
${TRUESEAMS_MESHLAB2025_COMMON_LIBRARY})")
  set(TRUESEAMS_PLUGIN_2025_FILE "$<TARGET_FILE:filter_trueseams_2025>")
endif()
