#pragma once
// mode13/shapes.hpp — the built-in shapes (also written to assets/ as OBJ files).
//
//   torus   major radius 1, minor radius 0.4, 32 x 16 quads, around the z axis (it lies in
//           the xy-plane, so at yaw = pitch = 0 the camera looks through its hole).
//           Vertex (i, j) = ((1 + 0.4 cos t) cos p, (1 + 0.4 cos t) sin p, 0.4 sin t) with
//           p = 2 pi i / 32, t = 2 pi j / 16; the first vertex is (1.4, 0, 0).
//   sphere  a UV sphere of radius 1 about the y axis: 32 segments x 16 rings, triangles at
//           the two poles, quads elsewhere.
//   cube    corners at (+-1, +-1, +-1) / sqrt(3): the farthest vertex is at distance 1.
// The sphere and cube are already fitted (docs/design.md), so `--mesh assets/sphere.obj` draws
// exactly what `--shape sphere` does. The torus keeps the size docs/design.md gives it, which
// fitting would change (its farthest vertex is at 1.4): `--mesh assets/torus.obj --no-fit`
// is the same as `--shape torus`.
#include <string_view>

#include "mode13/mesh_data.hpp"

namespace mode13 {

MeshData make_torus(int major_segments = 32, int minor_segments = 16, double major = 1.0,
                    double minor = 0.4);
MeshData make_sphere(int segments = 32, int rings = 16);
MeshData make_cube();

// "torus", "sphere" or "cube"; throws std::invalid_argument for any other name.
MeshData builtin_shape(std::string_view name);

}  // namespace mode13
