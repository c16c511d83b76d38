// shapes.cpp — the built-in shapes of shapes.hpp. Every polygon runs counter-clockwise seen
// from outside (its Newell normal points away from the centre, for the torus away from the
// tube's centre line); tests/test_shapes.cpp checks it. line = 0 throughout.
#include "mode13/shapes.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mode13 {
namespace {

void add(MeshData& mesh, std::initializer_list<uint32_t> corners) {
  mesh.polygons.push_back({std::vector<uint32_t>(corners), 0});
}

}  // namespace

MeshData make_torus(int major_segments, int minor_segments, double major, double minor) {
  if (major_segments < 3 || minor_segments < 3 || !(minor > 0) || !(major > minor)) {
    throw std::invalid_argument("make_torus: expected at least 3 x 3 segments and "
                                "major > minor > 0");
  }
  MeshData mesh;
  mesh.source = "torus";
  const double two_pi = 2 * std::numbers::pi;
  for (int i = 0; i < major_segments; ++i) {
    const double p = two_pi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      const double t = two_pi * j / minor_segments;
      const double ring = major + minor * std::cos(t);
      mesh.positions.push_back({ring * std::cos(p), ring * std::sin(p), minor * std::sin(t)});
    }
  }
  auto at = [&](int i, int j) {
    return static_cast<uint32_t>((i % major_segments) * minor_segments + j % minor_segments);
  };
  // Round the z axis (+p) first, then round the tube (+t): d/dp x d/dt points outward.
  for (int i = 0; i < major_segments; ++i) {
    for (int j = 0; j < minor_segments; ++j) {
      add(mesh, {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return mesh;
}

MeshData make_sphere(int segments, int rings) {
  if (segments < 3 || rings < 2) {
    throw std::invalid_argument("make_sphere: expected at least 3 segments and 2 rings");
  }
  MeshData mesh;
  mesh.source = "sphere";
  const double pi = std::numbers::pi;
  // Vertex 0 is the north pole (0, 1, 0), then rings - 1 circles of latitude from north to
  // south, `segments` vertices each, longitude turning right-handed about +y; the south pole
  // last. One vertex per pole keeps the sphere closed.
  mesh.positions.push_back({0, 1, 0});
  for (int k = 1; k < rings; ++k) {
    const double theta = pi * k / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * pi * s / segments;
      mesh.positions.push_back(
          {std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)});
    }
  }
  const auto south = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.push_back({0, -1, 0});
  auto at = [&](int k, int s) {  // circle k = 1..rings-1
    return static_cast<uint32_t>(1 + (k - 1) * segments + s % segments);
  };
  // South (+theta) first, then east (+phi): d/dtheta x d/dphi points outward.
  for (int s = 0; s < segments; ++s) add(mesh, {0, at(1, s), at(1, s + 1)});
  for (int k = 1; k + 1 < rings; ++k) {
    for (int s = 0; s < segments; ++s) {
      add(mesh, {at(k, s), at(k + 1, s), at(k + 1, s + 1), at(k, s + 1)});
    }
  }
  for (int s = 0; s < segments; ++s) add(mesh, {at(rings - 1, s), south, at(rings - 1, s + 1)});
  return mesh;
}

MeshData make_cube() {
  MeshData mesh;
  mesh.source = "cube";
  const double h = 1 / std::sqrt(3.0);
  // Corner index = x bit 1, y bit 2, z bit 4 (bit set: +h).
  for (int i = 0; i < 8; ++i) {
    mesh.positions.push_back({(i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h});
  }
  add(mesh, {1, 3, 7, 5});  // +x
  add(mesh, {0, 4, 6, 2});  // -x
  add(mesh, {2, 6, 7, 3});  // +y
  add(mesh, {0, 1, 5, 4});  // -y
  add(mesh, {4, 5, 7, 6});  // +z
  add(mesh, {0, 2, 3, 1});  // -z
  return mesh;
}

MeshData builtin_shape(std::string_view name) {
  if (name == "torus") return make_torus();
  if (name == "sphere") return make_sphere();
  if (name == "cube") return make_cube();
  throw std::invalid_argument("unknown shape `" + std::string(name) +
                              "` (expected torus, sphere or cube)");
}

}  // namespace mode13
