// hello_frame: the smallest mode13 program. The built-in torus, drawn once, into a PNG.
//   hello_frame [OUT.png]        (default: hello_frame.png)
#include <memory>

#include <mode13/mode13.hpp>

int main(int argc, char** argv) {
  // Initialise: a mesh ready for the pipeline, a frame to draw into, scratch space.
  const mode13::Mesh torus = mode13::prepare_mesh(mode13::make_torus());
  auto frame = std::make_unique<mode13::Frame>();  // 64000 bytes: not on the stack
  auto depth = std::make_unique<mode13::DepthBuffer>();
  mode13::Workspace work;  // keep it between frames: a frame then allocates nothing

  // Draw: the default DrawParams are `mode13 render`'s (distance 3, sun, ambient 3, ramp 1).
  mode13::DrawParams params;
  params.yaw = mode13::angle_from_degrees(30);
  mode13::render_frame(torus, params, /*background=*/0, *frame, *depth, work);

  // Close: the indices, through the palette, into a PNG.
  mode13::write_png(argc > 1 ? argv[1] : "hello_frame.png", *frame, mode13::default_palette());
}
