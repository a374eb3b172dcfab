# One Catch2 executable; test files mirror core/src (tests/<stage>/test_<file>.cpp).
find_package(Catch2 2 REQUIRED)
include(Catch)

file(GLOB_RECURSE TRUESEAMS_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/util/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/garment/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plan/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/seam/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/inspect/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/allowance/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fabric/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lift/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/seamline/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fold/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/stitch/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/pattern/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry/*.cpp)
add_executable(trueseams_tests test_main.cpp ${TRUESEAMS_TEST_SOURCES})
target_link_libraries(trueseams_tests PRIVATE trueseams Catch2::Catch2 nlohmann_json::nlohmann_json
  CGAL::CGAL NLopt::nlopt)
target_include_directories(trueseams_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(trueseams_tests PRIVATE
  TRUESEAMS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  TRUESEAMS_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  TRUESEAMS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TRUESEAMS_CLI="$<TARGET_FILE:trueseams_cli>")
add_dependencies(trueseams_tests trueseams_cli)
catch_discover_tests(trueseams_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
