// ci_check: what your own test looks like. Render a scene headless and compare it with a
// stored raw frame (64000 bytes, row-major), byte for byte; exit 0 when equal, 1 when not.
//   ci_check EXPECTED.raw [ACTUAL.raw]   (ACTUAL.raw: where to write this run's frame)
// Make EXPECTED.raw once with the same code (or `mode13 render --indices`) and commit it.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

#include <mode13/mode13.hpp>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ci_check EXPECTED.raw [ACTUAL.raw]\n");
    return 2;
  }
  // The scene under test: a sphere, flat-shaded, a point light above and to the left.
  const mode13::Mesh sphere = mode13::prepare_mesh(mode13::make_sphere());
  mode13::DrawParams params;
  params.shading = mode13::Shading::Flat;
  params.yaw = mode13::angle_from_degrees(20);
  params.light.kind = mode13::LightKind::Point;
  params.light.position = {mode13::pos_from_units(-2), mode13::pos_from_units(2), 0};
  params.ramp = 4;
  auto frame = std::make_unique<mode13::Frame>();
  auto depth = std::make_unique<mode13::DepthBuffer>();
  mode13::Workspace work;
  mode13::render_frame(sphere, params, 0, *frame, *depth, work);
  if (argc > 2) mode13::write_indices(argv[2], *frame);

  // The comparison: the integer pipeline draws the same bytes on every machine.
  std::ifstream in(argv[1], std::ios::binary);
  const std::vector<uint8_t> expected{std::istreambuf_iterator<char>(in), {}};
  if (expected.size() != frame->pixels.size()) {
    std::fprintf(stderr, "%s: %zu bytes, expected a raw frame of %zu\n", argv[1], expected.size(),
                 frame->pixels.size());
    return 1;
  }
  for (size_t i = 0; i < expected.size(); ++i) {
    if (expected[i] != frame->pixels[i]) {
      std::fprintf(stderr, "%s: pixel (%zu, %zu) is %d, expected %d\n", argv[1],
                   i % mode13::kFrameWidth, i / mode13::kFrameWidth, frame->pixels[i], expected[i]);
      return 1;
    }
  }
  std::printf("ci_check: the frame matches %s\n", argv[1]);
  return 0;
}
