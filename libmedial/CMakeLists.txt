# What is built on the engine: medial axis, offsets, equidistant surfaces, convex medial axis.
find_package(OpenMesh REQUIRED CONFIG)
file(GLOB_RECURSE medial_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(medial STATIC ${medial_sources})
add_library(vorotet::medial ALIAS medial)
vorotet_target_defaults(medial)
target_include_directories(medial
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# OpenMesh is public: half-edge meshes (medial::TriMesh) are part of the API.
target_link_libraries(medial PUBLIC voronoi OpenMeshCore PRIVATE OpenMeshTools TBB::tbb CGAL::CGAL
                      CGAL::Eigen3_support)
