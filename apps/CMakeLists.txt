find_package(CLI11 REQUIRED)

# The vorotet program: one file per subcommand under apps/vorotet/, each thin.
file(GLOB vorotet_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vorotet/*.cpp)
add_executable(vorotet ${vorotet_sources})
vorotet_target_defaults(vorotet)
target_link_libraries(vorotet PRIVATE vorotet::voronoi vorotet::medial CLI11::CLI11)
install(TARGETS vorotet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Benchmark programs: apps/bench_*.cpp, one executable each, over the harness (apps/bench/:
# child processes, records, stamps, Markdown) and the shapes of tests/shapes/. Each peer is a
# small library of its own, linked only into the programs that compare against it, never into
# the libraries: CGAL (AABB tree, alpha wrap), OpenVDB (meshToVolume, volumeToMesh), Embree 3.
if(VOROTET_BUILD_BENCH)
  add_library(vorotet_bench_harness STATIC bench/harness.cpp bench/scenes.cpp)
  vorotet_target_defaults(vorotet_bench_harness)
  target_include_directories(vorotet_bench_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(vorotet_bench_harness PRIVATE
                             VOROTET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(vorotet_bench_harness PUBLIC vorotet::voronoi PRIVATE vorotet_shapes)

  add_library(vorotet_bench_cgal STATIC bench/peer_cgal.cpp)
  vorotet_target_defaults(vorotet_bench_cgal)
  target_link_libraries(vorotet_bench_cgal PUBLIC vorotet_bench_harness PRIVATE CGAL::CGAL)

  list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
  find_package(OpenVDB REQUIRED)
  add_library(vorotet_bench_openvdb STATIC bench/peer_openvdb.cpp)
  vorotet_target_defaults(vorotet_bench_openvdb)
  target_link_libraries(vorotet_bench_openvdb PUBLIC vorotet_bench_harness OpenVDB::openvdb)

  find_package(embree 3 REQUIRED)
  add_library(vorotet_bench_embree STATIC bench/peer_embree.cpp)
  vorotet_target_defaults(vorotet_bench_embree)
  target_link_libraries(vorotet_bench_embree PUBLIC vorotet_bench_harness embree)

  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
  foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    vorotet_target_defaults(${name})
    target_link_libraries(${name} PRIVATE vorotet_bench_harness vorotet_shapes vorotet::voronoi
                          vorotet::medial TBB::tbb CLI11::CLI11)
  endforeach()
  target_link_libraries(bench_field PRIVATE vorotet_bench_cgal vorotet_bench_openvdb
                        vorotet_bench_embree)
  target_link_libraries(bench_offset PRIVATE vorotet_bench_cgal vorotet_bench_openvdb)
endif()
