# A consumer of the installed package: proves find_package(vorotet) works from a prefix.
cmake_minimum_required(VERSION 3.20)
project(vorotet_consumer LANGUAGES CXX)
find_package(vorotet 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vorotet::voronoi vorotet::medial)
