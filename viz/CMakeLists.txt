# viz/: trueseams-validate (issue 3).
#  - trueseams_validate_core: mesh reading, checks, cross-sections, JSON/HTML report
#    (CGAL + TBB, no VTK), so tests and other tools can use the checks without VTK;
#  - trueseams_validate_render: offscreen VTK pictures;
#  - trueseams-validate: the command line tool.

add_library(trueseams_validate_core
  src/triangle_soup.cpp src/thread_set.cpp src/validation.cpp src/cross_section.cpp src/report.cpp)
target_include_directories(trueseams_validate_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trueseams_validate_core PUBLIC trueseams nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL)
if(TBB_FOUND)
  target_link_libraries(trueseams_validate_core PRIVATE TBB::tbb)
  target_compile_definitions(trueseams_validate_core PRIVATE CGAL_LINKED_WITH_TBB TRUESEAMS_HAVE_TBB)
endif()
target_compile_options(trueseams_validate_core PRIVATE -Wall -Wextra -Wno-unused-parameter)

# VTK 9.1's CMake package needs MPI::MPI_C (C is enabled by the top-level project()).
find_package(MPI COMPONENTS C REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonColor FiltersCore FiltersSources FiltersGeometry
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation RenderingContext2D
  RenderingContextOpenGL2 ChartsCore ViewsContext2D IOImage InteractionStyle)
find_package(X11 REQUIRED)

add_library(trueseams_validate_render src/render.cpp)
target_link_libraries(trueseams_validate_render PUBLIC trueseams_validate_core PRIVATE ${VTK_LIBRARIES} X11::X11)
target_compile_options(trueseams_validate_render PRIVATE -Wall -Wextra -Wno-unused-parameter)
vtk_module_autoinit(TARGETS trueseams_validate_render MODULES ${VTK_LIBRARIES})

add_executable(trueseams_validate apps/trueseams_validate.cpp)
set_target_properties(trueseams_validate PROPERTIES OUTPUT_NAME trueseams-validate
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(trueseams_validate PRIVATE trueseams_validate_render trueseams_validate_core CLI11::CLI11)
if(TBB_FOUND)
  target_link_libraries(trueseams_validate PRIVATE TBB::tbb)
  target_compile_definitions(trueseams_validate PRIVATE TRUESEAMS_HAVE_TBB)
endif()
install(TARGETS trueseams_validate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# trueseams-gallery: every seam type sewn on the two-panel fixture, on one HTML page.
add_executable(trueseams_gallery apps/trueseams_gallery.cpp)
set_target_properties(trueseams_gallery PROPERTIES OUTPUT_NAME trueseams-gallery
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(trueseams_gallery PRIVATE trueseams_validate_render trueseams_validate_core CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS trueseams_gallery RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(TRUESEAMS_BUILD_TESTS)
  # The top level calls enable_testing() after add_subdirectory(viz); tests declared
  # here need it already.
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
  file(GLOB TRUESEAMS_VALIDATE_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/viz/*.cpp)
  # The test-name guard runs in both test executables.
  add_executable(trueseams_validate_tests ${TRUESEAMS_VALIDATE_TEST_SOURCES} ${PROJECT_SOURCE_DIR}/tests/util/test_test_names.cpp)
  target_link_libraries(trueseams_validate_tests PRIVATE trueseams_validate_render trueseams_validate_core Catch2::Catch2)
  # Shared test helpers (tests/apps/cli_runner.h, tests/fold/fold_test_support.h).
  target_include_directories(trueseams_validate_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(trueseams_validate_tests PRIVATE
    TRUESEAMS_VALIDATE_CLI="$<TARGET_FILE:trueseams_validate>"
    TRUESEAMS_CLI="$<TARGET_FILE:trueseams_cli>"
    TRUESEAMS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(trueseams_validate_tests trueseams_validate)
  catch_discover_tests(trueseams_validate_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # The rendering test skips (with a warning) without a display; run it once more under
  # Xvfb so that ctest really renders on headless machines.
  find_program(XVFB_RUN xvfb-run)
  # The seam gallery sews, validates and draws: it exits non-zero if a type fails to fold
  # or self-intersects.
  if(XVFB_RUN)
    add_test(NAME trueseams_gallery_four_types
      COMMAND bash ${PROJECT_SOURCE_DIR}/tests/under_xvfb.sh $<TARGET_FILE:trueseams_gallery> -o ${CMAKE_CURRENT_BINARY_DIR}/gallery_test
              --types "LSc 2.04.01,EFb 6.03.01,fold,BSa")
  else()
    add_test(NAME trueseams_gallery_four_types
      COMMAND $<TARGET_FILE:trueseams_gallery> -o ${CMAKE_CURRENT_BINARY_DIR}/gallery_test
              --types "LSc 2.04.01,EFb 6.03.01,fold,BSa")
  endif()
  if(XVFB_RUN)
    add_test(NAME trueseams_validate_render_xvfb
      COMMAND bash ${PROJECT_SOURCE_DIR}/tests/under_xvfb.sh $<TARGET_FILE:trueseams_validate_tests> "[render]"
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endif()
