#pragma once
// The side-by-side of `mode13 bench --llvmpipe`: the same scene drawn by Mesa's llvmpipe
// through OSMesa with fixed-function lighting, on one thread, timed the way mode13's frames
// are (clear, draw, glFinish; no read-back on either side).
//
// CONVENTIONS
//   One thread: LP_NUM_THREADS=0 is set before the context is made (llvmpipe reads it then),
//   so rasterisation runs on the calling thread as mode13's does.
//   Scene: docs/design.md's camera (glTranslate(0,0,-distance), glRotate pitch, yaw, roll;
//   gluPerspective(60, 4/3, 0.05, 100) in a 320x200 viewport), back faces culled, a depth
//   test, one light (a sun: w = 0; a point light: w = 1, GL's own per-vertex vector),
//   ambient/15 as the light model's ambient. Gouraud draws shared vertices with the
//   docs/design.md vertex normals, flat draws each polygon's corners with its face normal
//   (GL_FLAT). Polygons go as triangle fans in one vertex buffer and one index buffer.
//   GL comes from OSMesaGetProcAddress (offscreen.hpp): the executable links no libGL.
#include <memory>
#include <string>
#include <vector>

#include "mode13/mesh_data.hpp"

namespace mode13::platform {

struct FixedFunctionScene {
  const MeshData* mesh = nullptr;  // as drawn
  bool gouraud = true;
  bool point_light = false;
  Vec3d light = {-1, 1, 1};        // view space: position, or direction towards the light
  int ambient = 3;
  double distance = 3;
  std::vector<Vec3d> poses;        // yaw, pitch, roll (degrees)
};

class LlvmpipeTimer {
 public:
  // Makes the one-thread OSMesa context and uploads the mesh. Throws GlError.
  explicit LlvmpipeTimer(const FixedFunctionScene& scene);
  ~LlvmpipeTimer();
  LlvmpipeTimer(const LlvmpipeTimer&) = delete;
  LlvmpipeTimer& operator=(const LlvmpipeTimer&) = delete;

  // Draws every pose `repeat` times; ns per frame.
  double run(int repeat);
  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer() const;
  // Covered pixels of the last frame (a check that something was drawn).
  int covered_pixels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mode13::platform
