# The MeshLab filter plugins: thin adapters over libtrueseams (DESIGN.md §2).
#  - trueseams_meshlab_bridge: the core side shared by both (core_bridge, filter_catalog;
#    no Qt, no MeshLab), over libtrueseams and the validator's libraries;
#  - filter_trueseams: MeshLab 2020.09 (Debian's meshlab, meshlabserver), MeshFilterInterface;
#  - filter_trueseams_2025: MeshLab 2025.07 / PyMeshLab 2025.7.post1, FilterPlugin
#    (meshlab2025.cmake).
# filter_runner.cpp and meshlab_conversion.cpp are the MeshLab side; they are compiled
# once per MeshLab API, against that API's headers.
#
# MeshLab 2020.09: Debian's MeshLab ships no headers, so the plugin compiles against the
# matching Debian source package, which scripts/setup.sh unpacks (TRUESEAMS_MESHLAB_SRC),
# and links the libmeshlab-common.so of the installed meshlab package. When either is
# missing, configuring FAILS with a message saying what to do: the plugin is part of the
# product (TRUESEAMS_BUILD_PLUGIN defaults ON), so a silent skip would ship a build without
# it. Pass -DTRUESEAMS_BUILD_PLUGIN=OFF to build without it on purpose.

if(NOT TARGET trueseams_validate_render)
  message(FATAL_ERROR "TrueSeams plugins: the filters use the validator's libraries (viz/); configure with "
    "-DTRUESEAMS_BUILD_VIZ=ON, or turn the plugins off (-DTRUESEAMS_BUILD_PLUGIN=OFF -DTRUESEAMS_BUILD_PLUGIN_2025=OFF)")
endif()

# The core side, once for both adapters. Hidden symbols: linked into a MeshLab module, our
# copy of libtrueseams must not interpose on anything MeshLab has loaded.
add_library(trueseams_meshlab_bridge STATIC
  core_bridge.cpp core_bridge.h filter_catalog.cpp filter_catalog.h mesh_arrays.h)
set_target_properties(trueseams_meshlab_bridge PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(trueseams_meshlab_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(trueseams_meshlab_bridge PRIVATE -Wall -Wextra -Wno-unused-parameter)
target_link_libraries(trueseams_meshlab_bridge PUBLIC trueseams trueseams_validate_core trueseams_validate_render)

set(_ts_plugins_built "")
set(_ts_plugins_skipped "")

if(TRUESEAMS_BUILD_PLUGIN)  # (body left unindented, as it was before this block existed)
set(TRUESEAMS_MESHLAB_SRC "/usr/local/src/trueseams/meshlab-2020.09" CACHE PATH
  "MeshLab 2020.09 source tree (the Debian source package that scripts/setup.sh unpacks)")

set(_ts_plugin_hint
  "To fix: run scripts/setup.sh (it installs meshlab and unpacks its source package), or point "
  "-DTRUESEAMS_MESHLAB_SRC=<dir> at a MeshLab 2020.09 source tree, or configure with "
  "-DTRUESEAMS_BUILD_PLUGIN=OFF to build without the MeshLab plugin")
string(CONCAT _ts_plugin_hint ${_ts_plugin_hint})

if(NOT EXISTS "${TRUESEAMS_MESHLAB_SRC}/src/common/interfaces.h"
   OR NOT EXISTS "${TRUESEAMS_MESHLAB_SRC}/vcglib/vcg/complex/complex.h")
  message(FATAL_ERROR
    "TrueSeams plugin: no MeshLab 2020.09 source tree at TRUESEAMS_MESHLAB_SRC="
    "'${TRUESEAMS_MESHLAB_SRC}' (expected src/common/interfaces.h and vcglib/). "
    "${_ts_plugin_hint}.")
endif()
if(EXISTS "${TRUESEAMS_MESHLAB_SRC}/ML_VERSION")
  file(STRINGS "${TRUESEAMS_MESHLAB_SRC}/ML_VERSION" _ts_ml_version LIMIT_COUNT 1)
  if(NOT _ts_ml_version MATCHES "^2020\\.09")
    message(WARNING "TrueSeams plugin: ${TRUESEAMS_MESHLAB_SRC} is MeshLab '${_ts_ml_version}', "
      "the plugin is written for 2020.09; it must match the installed meshlab package.")
  endif()
endif()

# The meshlab package installs libmeshlab-common.so (no SONAME version) beside its plugins.
find_library(TRUESEAMS_MESHLAB_COMMON_LIBRARY NAMES meshlab-common
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/meshlab /usr/lib/meshlab /usr/lib64/meshlab
  PATH_SUFFIXES meshlab
  DOC "libmeshlab-common.so of the installed MeshLab 2020.09 (dpkg -L meshlab)")
if(NOT TRUESEAMS_MESHLAB_COMMON_LIBRARY)
  message(FATAL_ERROR "TrueSeams plugin: libmeshlab-common.so not found (is the meshlab package "
    "installed?). ${_ts_plugin_hint}.")
endif()
get_filename_component(TRUESEAMS_MESHLAB_LIB_DIR "${TRUESEAMS_MESHLAB_COMMON_LIBRARY}" DIRECTORY)

set(TRUESEAMS_MESHLAB_PLUGIN_INSTALL_DIR "${TRUESEAMS_MESHLAB_LIB_DIR}/plugins" CACHE PATH
  "Where 'cmake --install' puts libfilter_trueseams.so: MeshLab's system plugin folder by \
default, so MeshLab and meshlabserver load it (needs root; use DESTDIR to stage)")

set(OpenGL_GL_PREFERENCE GLVND)
find_package(Qt5 5.9 REQUIRED COMPONENTS Core Gui Widgets OpenGL Xml)
find_package(GLEW REQUIRED)

# The adapter as an object library: the module is these objects and nothing else, and
# the unit tests (tests/plugin) link the very same objects.
add_library(trueseams_meshlab_adapter OBJECT
  filter_trueseams.cpp filter_trueseams.h
  filter_runner.cpp filter_runner.h
  meshlab_conversion.cpp meshlab_conversion.h)
set_target_properties(trueseams_meshlab_adapter PROPERTIES
  AUTOMOC ON
  # Only qt_plugin_instance/qt_plugin_query_metadata (Q_DECL_EXPORT) leave the plugin:
  # our copy of libtrueseams and the vcg templates must not interpose on MeshLab's.
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(trueseams_meshlab_adapter SYSTEM PUBLIC
  ${TRUESEAMS_MESHLAB_SRC}/src ${TRUESEAMS_MESHLAB_SRC}/vcglib)
target_include_directories(trueseams_meshlab_adapter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# MESHLAB_SCALAR must match the one libmeshlab-common.so was built with (float).
target_compile_definitions(trueseams_meshlab_adapter PUBLIC MESHLAB_SCALAR=float)
target_compile_options(trueseams_meshlab_adapter PRIVATE -Wall -Wextra -Wno-unused-parameter)
target_link_libraries(trueseams_meshlab_adapter PUBLIC
  trueseams_meshlab_bridge Eigen3::Eigen
  ${TRUESEAMS_MESHLAB_COMMON_LIBRARY}
  Qt5::Core Qt5::Gui Qt5::Widgets Qt5::OpenGL Qt5::Xml GLEW::GLEW)

add_library(filter_trueseams MODULE $<TARGET_OBJECTS:trueseams_meshlab_adapter>)
set_target_properties(filter_trueseams PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(filter_trueseams PRIVATE trueseams_meshlab_adapter)
target_link_options(filter_trueseams PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:--no-undefined")

install(TARGETS filter_trueseams
  LIBRARY DESTINATION "${TRUESEAMS_MESHLAB_PLUGIN_INSTALL_DIR}" COMPONENT meshlab_plugin)
file(GLOB _ts_mlx ${PROJECT_SOURCE_DIR}/scripts/meshlab/*.mlx)
install(FILES ${_ts_mlx} ${PROJECT_SOURCE_DIR}/scripts/meshlab/run.sh
  DESTINATION ${CMAKE_INSTALL_DATADIR}/trueseams/meshlab COMPONENT meshlab_plugin)

# A private MeshLab for the tests, so nothing is installed to run them (DESIGN.md §2):
# meshlabserver looks for plugins in <binary dir>/../lib/<arch>/meshlab/plugins, so a copy
# of it in meshlab-sandbox/bin beside links to the system plugins, libmeshlab-common.so
# and our plugin runs exactly what a user's MeshLab runs.
find_program(TRUESEAMS_MESHLABSERVER meshlabserver DOC "meshlabserver of the meshlab package")
# The GUI too, for the test that drives MeshLab's Filter menu under Xvfb.
find_program(TRUESEAMS_MESHLAB_GUI meshlab DOC "MeshLab's GUI of the meshlab package")
set(TRUESEAMS_MESHLAB_SANDBOX ${CMAKE_CURRENT_BINARY_DIR}/meshlab-sandbox)
if(TRUESEAMS_MESHLABSERVER)
  add_custom_command(TARGET filter_trueseams POST_BUILD
    COMMAND ${CMAKE_COMMAND}
      -DSANDBOX=${TRUESEAMS_MESHLAB_SANDBOX}
      -DMESHLABSERVER=${TRUESEAMS_MESHLABSERVER}
      -DMESHLAB_GUI=${TRUESEAMS_MESHLAB_GUI}
      -DMESHLAB_LIB_DIR=${TRUESEAMS_MESHLAB_LIB_DIR}
      -DARCH=${CMAKE_LIBRARY_ARCHITECTURE}
      -DPLUGIN=$<TARGET_FILE:filter_trueseams>
      -P ${CMAKE_CURRENT_SOURCE_DIR}/make_sandbox.cmake
    COMMENT "TrueSeams: MeshLab sandbox in ${TRUESEAMS_MESHLAB_SANDBOX}"
    VERBATIM)
endif()

if(TRUESEAMS_BUILD_TESTS)
  # Tests are registered here, before the top-level enable_testing() has run.
  enable_testing()
  if(NOT TRUESEAMS_MESHLABSERVER)
    message(WARNING "TrueSeams plugin: meshlabserver not found, the [plugin] tests will fail; "
      "${_ts_plugin_hint}.")
  endif()
  # Unit level: the adapter's objects on in-memory MeshLab documents, no display needed.
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  add_executable(trueseams_plugin_tests ${PROJECT_SOURCE_DIR}/tests/plugin/test_plugin_adapter.cpp)
  target_link_libraries(trueseams_plugin_tests PRIVATE trueseams_meshlab_adapter Catch2::Catch2)
  catch_discover_tests(trueseams_plugin_tests TEST_PREFIX "plugin: "
    PROPERTIES LABELS plugin ENVIRONMENT QT_QPA_PLATFORM=offscreen)

  # End to end: the real meshlabserver in the sandbox, under xvfb-run.
  set(_ts_driver ${PROJECT_SOURCE_DIR}/tests/plugin/meshlabserver_test.sh)
  foreach(_ts_case inspect units no_texcoords select section)
    add_test(NAME plugin_meshlabserver_${_ts_case}
      COMMAND bash ${_ts_driver} ${_ts_case}
        ${TRUESEAMS_MESHLAB_SANDBOX}/bin/meshlabserver
        ${PROJECT_SOURCE_DIR}/scripts/meshlab
        ${CMAKE_CURRENT_BINARY_DIR}/test-work/${_ts_case})
    # 77: xvfb-run is missing, the only reason to skip.
    set_tests_properties(plugin_meshlabserver_${_ts_case} PROPERTIES
      SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS plugin)
  endforeach()

  # Same report as the CLI, on real data: the core writes the PLY MeshLab reads.
  add_executable(trueseams_write_test_ply ${PROJECT_SOURCE_DIR}/tests/plugin/write_test_ply.cpp)
  target_link_libraries(trueseams_write_test_ply PRIVATE trueseams)
  add_test(NAME plugin_meshlabserver_cli_parity
    COMMAND bash ${_ts_driver} cli_parity
      ${TRUESEAMS_MESHLAB_SANDBOX}/bin/meshlabserver
      ${PROJECT_SOURCE_DIR}/scripts/meshlab
      ${CMAKE_CURRENT_BINARY_DIR}/test-work/cli_parity
      $<TARGET_FILE:trueseams_write_test_ply> $<TARGET_FILE:trueseams_cli>
      ${PROJECT_SOURCE_DIR}/../shared/data)
  set_tests_properties(plugin_meshlabserver_cli_parity PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS plugin)

  foreach(_ts_case apply apply_bad_plan apply_overrides apply_drape)
    add_test(NAME plugin_meshlabserver_${_ts_case}
      COMMAND bash ${_ts_driver} ${_ts_case}
        ${TRUESEAMS_MESHLAB_SANDBOX}/bin/meshlabserver
        ${PROJECT_SOURCE_DIR}/scripts/meshlab
        ${CMAKE_CURRENT_BINARY_DIR}/test-work/${_ts_case}
        $<TARGET_FILE:trueseams_cli>)
    set_tests_properties(plugin_meshlabserver_${_ts_case} PROPERTIES
      SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS plugin)
  endforeach()

  # The bundled real skirt through apply.mlx, select.mlx and section.mlx, as a user chains them.
  add_test(NAME plugin_meshlabserver_skirt
    COMMAND bash ${_ts_driver} skirt
      ${TRUESEAMS_MESHLAB_SANDBOX}/bin/meshlabserver
      ${PROJECT_SOURCE_DIR}/scripts/meshlab
      ${CMAKE_CURRENT_BINARY_DIR}/test-work/skirt
      $<TARGET_FILE:trueseams_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(plugin_meshlabserver_skirt PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS plugin)

  # The GUI: Filters menu, dialogs, Apply, error box, driven with xdotool under Xvfb. The
  # screenshots are kept in test-artifacts/gui (docs/images/ has the README's copies).
  # Serial: its menu keystrokes are paced for a machine that is not busy with other tests.
  if(TRUESEAMS_MESHLAB_GUI)
    add_test(NAME plugin_meshlab_gui
      COMMAND bash ${PROJECT_SOURCE_DIR}/tests/plugin/meshlab_gui_test.sh
        ${TRUESEAMS_MESHLAB_SANDBOX}/bin/meshlab $<TARGET_FILE:trueseams_cli>
        ${CMAKE_CURRENT_BINARY_DIR}/test-work/gui ${CMAKE_CURRENT_BINARY_DIR}/test-artifacts/gui)
    set_tests_properties(plugin_meshlab_gui PROPERTIES
      SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS plugin RUN_SERIAL TRUE)
  else()
    message(WARNING "TrueSeams plugin: MeshLab's GUI (meshlab) not found, plugin_meshlab_gui is not registered")
  endif()
endif()
  list(APPEND _ts_plugins_built "MeshLab 2020.09 (filter_trueseams: MeshLab, meshlabserver)")
else()
  list(APPEND _ts_plugins_skipped "MeshLab 2020.09: TRUESEAMS_BUILD_PLUGIN=OFF")
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/meshlab2025.cmake)

foreach(_ts_p IN LISTS _ts_plugins_built)
  message(STATUS "TrueSeams MeshLab plugin: building for ${_ts_p}")
endforeach()
foreach(_ts_p IN LISTS _ts_plugins_skipped)
  message(STATUS "TrueSeams MeshLab plugin: SKIPPED ${_ts_p}")
endforeach()

# PyMeshLab tests (tests/python): the 2025.07 plugin inside pymeshlab 2025.7.post1, run with
# the project venv's Python. Registered whether or not the plugin was built: they skip (77,
# with the reason) only when the venv is absent, and fail when it exists but the plugin is
# missing.
if(TRUESEAMS_BUILD_TESTS)
  if(TRUESEAMS_HAVE_PLUGIN_2025)
    set(_ts_py_plugin "$<TARGET_FILE:filter_trueseams_2025>")
  else()
    set(_ts_py_plugin "${CMAKE_CURRENT_BINARY_DIR}/meshlab-2025.07/libfilter_trueseams.so")
  endif()
  find_program(TRUESEAMS_XVFB_RUN xvfb-run)
  foreach(_ts_case apply_skirt inspect select bad_input drape cross_section readme)
    set(_ts_cmd bash ${PROJECT_SOURCE_DIR}/tests/python/run.sh "${TRUESEAMS_PYTHON}" ${_ts_case}
      --plugin ${_ts_py_plugin} --cli $<TARGET_FILE:trueseams_cli> --source ${PROJECT_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/test-work/pymeshlab_${_ts_case} --shared ${PROJECT_SOURCE_DIR}/../shared/data)
    # The cross-section is drawn with VTK, which needs a display.
    if(_ts_case STREQUAL "cross_section" AND TRUESEAMS_XVFB_RUN)
      set(_ts_cmd bash ${PROJECT_SOURCE_DIR}/tests/under_xvfb.sh ${_ts_cmd})
    endif()
    add_test(NAME pymeshlab_${_ts_case} COMMAND ${_ts_cmd})
    set_tests_properties(pymeshlab_${_ts_case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "plugin;pymeshlab")
  endforeach()
endif()
