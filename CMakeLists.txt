cmake_minimum_required(VERSION 3.20)
project(vorotet VERSION 0.1.0 DESCRIPTION "Voronoi diagrams of triangles in 3D" LANGUAGES CXX)

option(VOROTET_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VOROTET_BUILD_BENCH "Build the benchmark programs (need OpenVDB, Embree)" ON)
option(VOROTET_BUILD_APPS "Build the vorotet command-line program" ON)
option(VOROTET_BUILD_MESH "Build vorotet-mesh (TetGen, AGPL-3.0: its own program)" ON)
option(VOROTET_SANITIZE "Build every Vorotet target with ASan+UBSan" OFF)
option(VOROTET_BUILD_PYTHON "Build the Python module vorotet (pybind11, python3-numpy)" ON)
# libFuzzer targets of the readers and the scene build (tests/fuzz/, docs/RELIABILITY.md);
# clang only. Instruments every Vorotet target for coverage with ASan+UBSan.
option(VOROTET_BUILD_FUZZ "Build the libFuzzer targets (clang; see scripts/fuzz.sh)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(VorotetTargets)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)

add_subdirectory(libvoronoi)
add_subdirectory(libmedial)
add_subdirectory(tests/shapes)  # vorotet_shapes, for the tests and the benchmarks
if(VOROTET_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(VOROTET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VOROTET_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(GNUInstallDirs)
if(VOROTET_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Exported package: find_package(vorotet) gives vorotet::voronoi and vorotet::medial.
include(CMakePackageConfigHelpers)
install(TARGETS voronoi medial EXPORT vorotetTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY libvoronoi/include/voronoi libmedial/include/medial
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT vorotetTargets NAMESPACE vorotet::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vorotet)
configure_package_config_file(cmake/vorotetConfig.cmake.in
        ${CMAKE_CURRENT_BINARY_DIR}/vorotetConfig.cmake
        INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vorotet)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vorotetConfigVersion.cmake
        COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vorotetConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/vorotetConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vorotet)
