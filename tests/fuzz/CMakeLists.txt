# libFuzzer targets for the garment readers, the plan reader and the validator's mesh
# reader (scripts/fuzz.sh builds and runs them). They compile the sources they test
# themselves (util, garment, io, plan, ...) with the sanitizers, so the rest of the core
# need not be built with them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "TRUESEAMS_BUILD_FUZZERS needs clang (libFuzzer); fuzz targets skipped")
  return()
endif()

set(TS_CORE ${PROJECT_SOURCE_DIR}/core)
file(GLOB TS_FUZZ_LIB_SOURCES CONFIGURE_DEPENDS
  ${TS_CORE}/src/util/*.cpp ${TS_CORE}/src/garment/*.cpp ${TS_CORE}/src/io/*.cpp)
add_library(trueseams_io_fuzz STATIC ${TS_FUZZ_LIB_SOURCES})
target_include_directories(trueseams_io_fuzz PUBLIC ${TS_CORE}/include)
target_link_libraries(trueseams_io_fuzz PUBLIC OpenMeshCore Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(trueseams_io_fuzz PUBLIC _USE_MATH_DEFINES)
target_compile_options(trueseams_io_fuzz PUBLIC -g -O1 -fno-omit-frame-pointer
  -fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize=fuzzer-no-link)
target_link_options(trueseams_io_fuzz PUBLIC -fsanitize=address,undefined)

foreach(reader obj ply garmentcode)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE trueseams_io_fuzz)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
endforeach()

# Plans: reader, resolution, allowance specs and band budget (no CGAL in any of them).
file(GLOB TS_FUZZ_PLAN_SOURCES CONFIGURE_DEPENDS ${TS_CORE}/src/plan/*.cpp)
add_library(trueseams_plan_fuzz STATIC ${TS_FUZZ_PLAN_SOURCES}
  ${TS_CORE}/src/allowance/allowance_plan.cpp ${TS_CORE}/src/allowance/band_budget.cpp)
target_link_libraries(trueseams_plan_fuzz PUBLIC trueseams_io_fuzz PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(trueseams_plan_fuzz PRIVATE
  TRUESEAMS_DATA_DIR="${TS_CORE}" TRUESEAMS_INSTALL_DATA_DIR="${TS_CORE}")
add_executable(fuzz_plan fuzz_plan.cpp)
target_link_libraries(fuzz_plan PRIVATE trueseams_plan_fuzz)
target_link_options(fuzz_plan PRIVATE -fsanitize=fuzzer)

# The validator's mesh reader (viz/src/triangle_soup.cpp; viz need not be configured).
add_executable(fuzz_soup fuzz_soup.cpp ${PROJECT_SOURCE_DIR}/viz/src/triangle_soup.cpp)
target_include_directories(fuzz_soup PRIVATE ${PROJECT_SOURCE_DIR}/viz/include)
target_link_libraries(fuzz_soup PRIVATE trueseams_io_fuzz)
target_link_options(fuzz_soup PRIVATE -fsanitize=fuzzer)
