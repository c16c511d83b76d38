// demo_video: a demo file (docs/demos.md) and its music into a video, every frame with the
// samples that play while it is shown, so the sound ends with the last frame.
//   demo_video DEMO.toml OUT.mp4|OUT.webm|OUT.mkv [SCALE]   (4:3 at 320 x SCALE; default 2, 640x480)
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include <mode13/mode13.hpp>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: demo_video DEMO.toml OUT.mp4|OUT.webm|OUT.mkv [SCALE]\n";
    return 2;
  }
  try {
    // Initialise: the demo and its meshes, its music if it names one, and the video file.
    mode13::Warnings warnings;
    const mode13::Demo demo = mode13::load_demo(argv[1], warnings);
    const mode13::DemoMeshes meshes = mode13::load_demo_meshes(demo, warnings);
    for (const std::string& w : warnings) std::cerr << "warning: " << w << '\n';
    std::optional<mode13::Music> music;
    if (!demo.music.empty()) music = mode13::Music::load(demo.music);
    const int scale = argc > 3 ? std::atoi(argv[3]) : 2;
    mode13::VideoWriter video(argv[2], {.width = mode13::video_width(scale),
                                        .height = mode13::video_height(mode13::Aspect::Display4x3, scale),
                                        .rate = demo.clock.rate,
                                        .sound = music.has_value()});
    auto frame = std::make_unique<mode13::Frame>();
    auto depth = std::make_unique<mode13::DepthBuffer>();
    mode13::Workspace work;

    // Loop: each frame drawn, then given to the video with its own stretch of the music.
    std::vector<int16_t> samples;
    for (int64_t n = 0; n < demo.frames; ++n) {
      const mode13::DemoFrame shown = mode13::demo_frame(demo, meshes, n);
      mode13::render_scene(shown.items, shown.background, *frame, *depth, work);
      samples.resize(video.samples_for(n));
      if (music) music->render(samples);
      video.add_frame(*frame, shown.palette, samples);
    }

    // Close: the file appears only now, complete (until then it is a temporary beside it).
    video.finish();
    std::cout << "demo_video: " << video.frames() << " frames" << (music ? " and their music" : "") << " to "
              << argv[2] << '\n';
  } catch (const std::exception& e) {  // LoadError, IoError and misuse name what failed
    std::cerr << e.what() << '\n';
    return 1;
  }
}
