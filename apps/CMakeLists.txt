find_package(CLI11 REQUIRED)

# The vorotet program: one file per subcommand under apps/vorotet/, each thin.
file(GLOB vorotet_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vorotet/*.cpp)
add_executable(vorotet ${vorotet_sources})
vorotet_target_defaults(vorotet)
target_link_libraries(vorotet PRIVATE vorotet::voronoi vorotet::medial CLI11::CLI11)
install(TARGETS vorotet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Benchmark programs: apps/bench_*.cpp, one executable each. Peers (CGAL, OpenVDB, Embree) are
# linked here only, never into the libraries.
if(VOROTET_BUILD_BENCH)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
  foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    vorotet_target_defaults(${name})
    target_link_libraries(${name} PRIVATE vorotet::voronoi vorotet::medial CGAL::CGAL
                          CGAL::Eigen3_support TBB::tbb CLI11::CLI11)
  endforeach()

  # bench_field compares against OpenVDB (meshToVolume) and Embree 3 (rtcPointQuery), and
  # bench_offset against OpenVDB (meshToVolume + volumeToMesh); only those targets link them.
  if(TARGET bench_field OR TARGET bench_offset)
    list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
    find_package(OpenVDB REQUIRED)
  endif()
  if(TARGET bench_field)
    find_package(embree 3 REQUIRED)
    target_link_libraries(bench_field PRIVATE OpenVDB::openvdb embree)
  endif()
  if(TARGET bench_offset)
    target_link_libraries(bench_offset PRIVATE OpenVDB::openvdb)
  endif()
endif()
