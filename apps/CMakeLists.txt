find_package(CLI11 REQUIRED)

# The subcommands' shared plumbing (options, errors, outputs all or none, scene loading), for
# vorotet and vorotet-mesh.
add_library(vorotet_cli STATIC vorotet/cli.cpp vorotet/scene_loading.cpp)
vorotet_target_defaults(vorotet_cli)
target_include_directories(vorotet_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/vorotet)
target_link_libraries(vorotet_cli PUBLIC vorotet::voronoi CLI11::CLI11)

# The vorotet program: one file per subcommand under apps/vorotet/, each thin.
file(GLOB vorotet_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vorotet/cmd_*.cpp)
add_executable(vorotet vorotet/main.cpp ${vorotet_sources})
vorotet_target_defaults(vorotet)
target_link_libraries(vorotet PRIVATE vorotet_cli vorotet::voronoi vorotet::medial CLI11::CLI11)
install(TARGETS vorotet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# vorotet-mesh: tetrahedral meshes through TetGen 1.5, which is AGPL-3.0. TetGen is linked only
# here (vorotet_tetmesh: the one file that includes tetgen.h, with the meshes' measures and
# writers) and into its test, never into the libraries or vorotet (docs/MESHING.md).
if(VOROTET_BUILD_MESH)
  find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
  find_library(TETGEN_LIBRARY tet REQUIRED)
  add_library(vorotet_tetmesh STATIC mesh/tetmesh.cpp mesh/quality.cpp mesh/tet_io.cpp
              mesh/shell_surface.cpp)
  vorotet_target_defaults(vorotet_tetmesh)
  target_include_directories(vorotet_tetmesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mesh
                             PRIVATE ${TETGEN_INCLUDE_DIR})
  target_compile_definitions(vorotet_tetmesh PRIVATE TETLIBRARY)
  target_link_libraries(vorotet_tetmesh PUBLIC vorotet::medial PRIVATE ${TETGEN_LIBRARY})

  add_executable(vorotet-mesh mesh/main.cpp mesh/mesh_commands.cpp mesh/cmd_shell.cpp)
  vorotet_target_defaults(vorotet-mesh)
  target_link_libraries(vorotet-mesh PRIVATE vorotet_tetmesh vorotet_cli vorotet::medial)
  install(TARGETS vorotet-mesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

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
