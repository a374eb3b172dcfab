# libtrueseams: the whole algorithm, no Qt, no VTK, no MeshLab.
# Sources are globbed so that each stage can add files without touching this list.
file(GLOB_RECURSE TRUESEAMS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE TRUESEAMS_CORE_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/trueseams/*.h)

add_library(trueseams ${TRUESEAMS_CORE_SOURCES} ${TRUESEAMS_CORE_HEADERS})
add_library(TrueSeams::trueseams ALIAS trueseams)
target_include_directories(trueseams PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trueseams
  PUBLIC Eigen3::Eigen OpenMeshCore OpenMeshTools
  PRIVATE NLopt::nlopt CGAL::CGAL nlohmann_json::nlohmann_json)
# OpenMesh headers need M_PI and friends.
target_compile_definitions(trueseams PUBLIC _USE_MATH_DEFINES
  TRUESEAMS_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  TRUESEAMS_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/trueseams")
target_compile_definitions(trueseams PRIVATE TRUESEAMS_VERSION="${PROJECT_VERSION}")
if(TBB_FOUND)
  target_link_libraries(trueseams PRIVATE TBB::tbb)
  target_compile_definitions(trueseams PRIVATE CGAL_LINKED_WITH_TBB TRUESEAMS_HAVE_TBB)
endif()
target_compile_options(trueseams PRIVATE -Wall -Wextra -Wno-unused-parameter -Wno-maybe-uninitialized)

file(GLOB TRUESEAMS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/trueseams/*.cpp)
add_executable(trueseams_cli ${TRUESEAMS_CLI_SOURCES})
set_target_properties(trueseams_cli PROPERTIES OUTPUT_NAME trueseams
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(trueseams_cli PRIVATE trueseams CLI11::CLI11 nlohmann_json::nlohmann_json)

install(TARGETS trueseams trueseams_cli
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/trueseams DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY seam_types stitch_types DESTINATION ${CMAKE_INSTALL_DATADIR}/trueseams)
