// Test-only fixtures shared by every test suite: the labeler's stress shapes, demo-mesh paths,
// seeds and random points. The generated shapes themselves are in tests/shapes/shapes.h
// (library vorotet_shapes, shared with the benchmarks).
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "voronoi/scene.h"

namespace vorotet_test {

using voronoi::Scene;
using voronoi::Vec3;

/// The shapes that stress the labeler: thin slivers, coplanar and touching triangles, a nearly
/// flat fan, an open grid, interpenetrating objects, a tiny sphere at 1e7 coordinates, a box.
std::vector<std::pair<std::string, Scene>> property_shapes();

/// Absolute paths of the CGAL demo meshes that are present (data/cgal/NAME.off), in order.
std::vector<std::string> demo_meshes(const std::vector<std::string>& names);

/// Seed for a random test: $VOROTET_SEED if set, else a fixed default; printed to stdout.
std::uint64_t seed_for(const std::string& test_name, std::uint64_t fallback = 20261213);

/// Random points in the box grown by `margin` times its diagonal.
std::vector<Vec3> random_points(const Scene& s, std::size_t n, double margin, std::mt19937_64& rng);

}  // namespace vorotet_test
