# libFuzzer targets for the garment readers (scripts/fuzz.sh builds and runs them).
# They compile the reader sources themselves (util, garment, io) with the sanitizers, so
# the rest of the core need not be built with them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "TRUESEAMS_BUILD_FUZZERS needs clang (libFuzzer); fuzz targets skipped")
  return()
endif()

set(TS_CORE ${PROJECT_SOURCE_DIR}/core)
file(GLOB TS_FUZZ_LIB_SOURCES CONFIGURE_DEPENDS
  ${TS_CORE}/src/util/*.cpp ${TS_CORE}/src/garment/*.cpp ${TS_CORE}/src/io/*.cpp)
add_library(trueseams_io_fuzz STATIC ${TS_FUZZ_LIB_SOURCES})
target_include_directories(trueseams_io_fuzz PUBLIC ${TS_CORE}/include)
target_link_libraries(trueseams_io_fuzz PUBLIC OpenMeshCore PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(trueseams_io_fuzz PUBLIC _USE_MATH_DEFINES)
target_compile_options(trueseams_io_fuzz PUBLIC -g -O1 -fno-omit-frame-pointer
  -fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize=fuzzer-no-link)
target_link_options(trueseams_io_fuzz PUBLIC -fsanitize=address,undefined)

foreach(reader obj ply garmentcode)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE trueseams_io_fuzz)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
endforeach()
