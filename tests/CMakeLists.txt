find_package(GTest REQUIRED)
include(GoogleTest)

# Shared validators and test-only fixtures (tests/common/); the generated shapes are the
# vorotet_shapes library (tests/shapes/, shared with the benchmarks).
file(GLOB test_common_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(vorotet_test_common STATIC ${test_common_sources})
vorotet_target_defaults(vorotet_test_common)
target_include_directories(vorotet_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vorotet_test_common PUBLIC vorotet_shapes vorotet::voronoi vorotet::medial GTest::gtest
                      PRIVATE CGAL::CGAL)
target_compile_definitions(vorotet_test_common PUBLIC
  VOROTET_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  VOROTET_DATA="${PROJECT_SOURCE_DIR}/data"
  VOROTET_BINARY_DIR="${PROJECT_BINARY_DIR}")

# vorotet_test(NAME LABEL unit|regression SOURCES ... [LIBS ...])
function(vorotet_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  vorotet_target_defaults(${name})
  target_link_libraries(${name} PRIVATE vorotet_test_common GTest::gtest_main ${T_LIBS})
  # Test suites named *Slow are labelled `slow` (run by hand before closing an issue); suites
  # named *Release are labelled `release`: heavier real-mesh checks, run by CI in the Release
  # build only (too slow under the sanitizers).
  gtest_discover_tests(${name} TEST_FILTER "*-*Slow.*:*Release.*" PROPERTIES LABELS ${T_LABEL}
                       DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(${name} TEST_FILTER "*Release.*" PROPERTIES LABELS release
                       DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(${name} TEST_FILTER "*Slow.*" PROPERTIES LABELS slow
                       DISCOVERY_TIMEOUT 60)
endfunction()

# One line per suite; suites mirror the libraries.
vorotet_test(test_geometry LABEL unit SOURCES voronoi/test_geometry.cpp)
vorotet_test(test_sites LABEL unit SOURCES voronoi/test_sites.cpp)
vorotet_test(test_nearest LABEL unit SOURCES voronoi/test_nearest.cpp)
vorotet_test(test_defects LABEL unit SOURCES voronoi/test_defects.cpp)
vorotet_test(test_solid_union LABEL unit SOURCES voronoi/test_solid_union.cpp)
vorotet_test(test_labeler LABEL unit SOURCES voronoi/test_labeler.cpp)
vorotet_test(test_distance_field LABEL unit SOURCES voronoi/test_distance_field.cpp)
vorotet_test(test_convex_medial_axis LABEL unit SOURCES medial/test_convex_medial_axis.cpp LIBS CGAL::CGAL CGAL::Eigen3_support)
vorotet_test(test_winding_number LABEL unit SOURCES voronoi/test_winding_number.cpp)
vorotet_test(test_nrrd LABEL unit SOURCES voronoi/test_nrrd.cpp)
vorotet_test(test_read_scene LABEL unit SOURCES voronoi/test_read_scene.cpp LIBS CGAL::CGAL)
target_include_directories(test_read_scene PRIVATE ${PROJECT_SOURCE_DIR}/libvoronoi/src)
# vorotet-mesh's TetGen meshes (AGPL-3.0 like the program: this test links TetGen too).
if(TARGET vorotet_tetmesh)
  vorotet_test(test_tetmesh LABEL unit SOURCES mesh/test_tetmesh.cpp LIBS vorotet_tetmesh)
endif()
if(TARGET vorotet-mesh)
  add_test(NAME cli.mesh COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mesh.sh
           $<TARGET_FILE:vorotet-mesh> ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(cli.mesh PROPERTIES LABELS unit)
endif()
if(TARGET vorotet)
  add_test(NAME cli.bad_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_inputs.sh
           $<TARGET_FILE:vorotet> ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(cli.bad_inputs PROPERTIES LABELS unit)
  add_test(NAME cli.options COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/options.sh
           $<TARGET_FILE:vorotet> ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(cli.options PROPERTIES LABELS unit)
endif()
vorotet_test(test_tet_grid LABEL unit SOURCES voronoi/test_tet_grid.cpp LIBS TBB::tbb)
vorotet_test(test_polygonize LABEL unit SOURCES voronoi/test_polygonize.cpp)
# The in-cell model and complex are internal to libvoronoi: their tests read the library's
# private headers.
vorotet_test(test_cell_model LABEL unit SOURCES voronoi/test_cell_model.cpp)
target_include_directories(test_cell_model PRIVATE ${PROJECT_SOURCE_DIR}/libvoronoi/src)
vorotet_test(test_cell_complex LABEL unit SOURCES voronoi/test_cell_complex.cpp)
target_include_directories(test_cell_complex PRIVATE ${PROJECT_SOURCE_DIR}/libvoronoi/src)
vorotet_test(test_cell_analysis LABEL unit SOURCES voronoi/test_cell_analysis.cpp)
target_include_directories(test_cell_analysis PRIVATE ${PROJECT_SOURCE_DIR}/libvoronoi/src)
vorotet_test(test_equidistant LABEL unit SOURCES medial/test_equidistant.cpp)
vorotet_test(test_mesh_validators LABEL unit SOURCES medial/test_mesh_validators.cpp LIBS CGAL::CGAL)
vorotet_test(test_offset LABEL unit SOURCES medial/test_offset.cpp)
# The offsets' internal pocket tests: the library's private headers, CGAL as the oracle.
vorotet_test(test_pockets LABEL unit SOURCES medial/test_pockets.cpp LIBS CGAL::CGAL)
target_include_directories(test_pockets PRIVATE ${PROJECT_SOURCE_DIR}/libmedial/src)
vorotet_test(test_simplify LABEL unit SOURCES medial/test_simplify.cpp)
vorotet_test(test_refine LABEL unit SOURCES medial/test_refine.cpp)
# The offsets' fold repair: an internal stage (the library's private headers).
vorotet_test(test_unfold LABEL unit SOURCES medial/test_unfold.cpp)
target_include_directories(test_unfold PRIVATE ${PROJECT_SOURCE_DIR}/libmedial/src)
