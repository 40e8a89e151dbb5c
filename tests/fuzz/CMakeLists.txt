# libFuzzer targets (docs/RELIABILITY.md, "Fuzzing"): one per reader (OFF, OBJ, STL, PLY), each
# calling the format's parser on the input bytes, and one for the scene build (read_scene, weld,
# sites, defects). Run them with scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VOROTET_BUILD_FUZZ needs clang (libFuzzer), e.g. "
                      "-DCMAKE_CXX_COMPILER=clang++; this is ${CMAKE_CXX_COMPILER_ID}")
endif()

# vorotet_fuzz_target(NAME SOURCE [DEFINITIONS ...])
function(vorotet_fuzz_target name source)
  add_executable(${name} ${source})
  vorotet_target_defaults(${name})
  target_compile_definitions(${name} PRIVATE ${ARGN})
  # The readers' parsers are internal to libvoronoi (src/detail/io_formats.h).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/libvoronoi/src
                                             ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE vorotet::voronoi)
endfunction()

foreach(format off obj stl ply)
  vorotet_fuzz_target(fuzz_read_${format} fuzz_reader.cpp VOROTET_FUZZ_PARSER=parse_${format}
                      VOROTET_FUZZ_NAME="fuzz.${format}")
endforeach()
vorotet_fuzz_target(fuzz_scene fuzz_scene.cpp)
