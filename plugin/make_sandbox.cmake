# cmake -P script, run after each build of the plugin: a private MeshLab whose plugin
# folder holds the system plugins and ours (see CMakeLists.txt). Inputs: SANDBOX,
# MESHLABSERVER, MESHLAB_LIB_DIR (holds libmeshlab-common.so and plugins/), ARCH,
# PLUGIN (our built module); MESHLAB_GUI (the meshlab GUI binary, optional).
foreach(var SANDBOX MESHLABSERVER MESHLAB_LIB_DIR ARCH PLUGIN)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "make_sandbox.cmake: ${var} is not set")
  endif()
endforeach()

set(lib_dir "${SANDBOX}/lib/${ARCH}/meshlab")
set(plugin_dir "${lib_dir}/plugins")
file(MAKE_DIRECTORY "${SANDBOX}/bin" "${plugin_dir}")

# A copy, not a link: MeshLab derives its plugin folder from the binary's own directory
# (QCoreApplication::applicationDirPath, which resolves links).
set(binaries "${MESHLABSERVER}")
if(MESHLAB_GUI AND EXISTS "${MESHLAB_GUI}")
  list(APPEND binaries "${MESHLAB_GUI}")
endif()
file(COPY ${binaries} DESTINATION "${SANDBOX}/bin" FILE_PERMISSIONS
  OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# Relinked every time, so a stale link from an earlier MeshLab never survives.
file(CREATE_LINK "${MESHLAB_LIB_DIR}/libmeshlab-common.so" "${lib_dir}/libmeshlab-common.so" SYMBOLIC)
file(GLOB old_links "${plugin_dir}/*.so")
if(old_links)
  file(REMOVE ${old_links})
endif()
file(GLOB system_plugins "${MESHLAB_LIB_DIR}/plugins/*.so")
get_filename_component(ours "${PLUGIN}" NAME)
foreach(p IN LISTS system_plugins)
  get_filename_component(name "${p}" NAME)
  if(NOT name STREQUAL ours)  # a system-installed TrueSeams plugin must not shadow this build
    file(CREATE_LINK "${p}" "${plugin_dir}/${name}" SYMBOLIC)
  endif()
endforeach()
file(CREATE_LINK "${PLUGIN}" "${plugin_dir}/${ours}" SYMBOLIC)
