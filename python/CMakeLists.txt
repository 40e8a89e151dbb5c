# The Python module `vorotet` (issue #28): pybind11 bindings over the public headers of
# libvoronoi and libmedial, numpy arrays in and out (docs/python.md). Built against Debian's
# python3 (/usr/bin/python3, which has python3-numpy) unless -DPython3_EXECUTABLE says otherwise.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "The Python module needs python3-dev and pybind11-dev (scripts/setup.sh "
                      "installs them); configure with -DVOROTET_BUILD_PYTHON=OFF to go without it")
endif()

# No CGAL header in any of these files (each would cost ~20 s to compile). NO_EXTRAS: no LTO
# (pybind11's default, a serial link-time recompile of the whole module) and no strip.
pybind11_add_module(vorotet_python MODULE NO_EXTRAS vorotet_module.cpp convert.cpp
                    bind_queries.cpp bind_jobs.cpp)
vorotet_target_defaults(vorotet_python)
set_target_properties(vorotet_python PROPERTIES OUTPUT_NAME vorotet
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(vorotet_python PRIVATE vorotet::voronoi vorotet::medial)

# Installed into PREFIX/lib/python3/dist-packages (Debian's layout, on sys.path for PREFIX=/usr);
# for another prefix: PYTHONPATH=PREFIX/lib/python3/dist-packages.
set(VOROTET_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where cmake --install puts the vorotet module, relative to the prefix")
install(TARGETS vorotet_python LIBRARY DESTINATION ${VOROTET_PYTHON_INSTALL_DIR})

# The pytest suite (python/tests): the module against the CLI's outputs, analytic answers, bad
# arrays. Needs the vorotet program for the comparisons.
if(VOROTET_BUILD_TESTS AND TARGET vorotet)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set(environment PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} PYTHONDONTWRITEBYTECODE=1
      VOROTET_CLI=$<TARGET_FILE:vorotet> VOROTET_DATA=${PROJECT_SOURCE_DIR}/data
      VOROTET_DOCS=${PROJECT_SOURCE_DIR}/docs)
  set_tests_properties(python.pytest PROPERTIES LABELS unit ENVIRONMENT "${environment}")
endif()
