// hello_frame: the smallest mode13 program. The built-in torus, drawn once, into a PNG.
//   hello_frame [OUT.png]        (default: hello_frame.png)
#include <mode13/mode13.hpp>

using namespace mode13;
using namespace mode13::literals;  // 3_units, 30_deg

int main(int argc, char** argv) {
  // Initialise: a scene (the built-in palette, the sun from the upper left, ambient 3) and
  // one object in it, 3 units in front of the camera, turned 30 degrees about its y axis.
  Scene scene;
  scene.add(shape_model("torus"), {0_units, 0_units, -3_units}).yaw = 30_deg;

  // Draw: the renderer owns the frame (320x200 palette indices) and its scratch space.
  Renderer renderer;
  const Frame& frame = renderer.draw(scene);

  // Close: the indices, through the palette, into a PNG.
  write_png(argc > 1 ? argv[1] : "hello_frame.png", frame, scene.palette);
}
