# The engine. Sources are listed by area; CGAL is confined to the few files that need it
# (its headers cost ~20 s of compile time per translation unit).
file(GLOB_RECURSE voronoi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(voronoi STATIC ${voronoi_sources})
add_library(vorotet::voronoi ALIAS voronoi)
vorotet_target_defaults(voronoi)
target_include_directories(voronoi
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(voronoi PUBLIC Eigen3::Eigen PRIVATE TBB::tbb CGAL::CGAL)
