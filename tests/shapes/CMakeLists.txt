# Shapes generated in code, shared by the test suites and the benchmark programs (namespace
# vorotet_shapes, header shapes/shapes.h). Built when tests or benchmarks are.
if(NOT (VOROTET_BUILD_TESTS OR VOROTET_BUILD_BENCH))
  return()
endif()
add_library(vorotet_shapes STATIC shapes.cpp paper.cpp parts.cpp polytopes.cpp)
vorotet_target_defaults(vorotet_shapes)
target_include_directories(vorotet_shapes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(vorotet_shapes PUBLIC vorotet::voronoi PRIVATE CGAL::CGAL)
