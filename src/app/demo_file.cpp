// demo_file.cpp — a demo file (timeline.hpp) played by render and capture: each frame drawn
// only when its geometry changed, re-presented when only its palette did, skipped when
// neither did (DemoPlayer, commands.hpp).
#include <cinttypes>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "mode13/files.hpp"
#include "mode13/image_io.hpp"

namespace mode13::app {

DemoPlayer::DemoPlayer(const std::string& path, Warnings& warnings)
    : demo_(load_demo(path, warnings)),
      meshes_(load_demo_meshes(demo_, warnings)),
      frame_(std::make_unique<Frame>()),
      depth_(std::make_unique<DepthBuffer>()),
      counts_(demo_.parts.size() + 1) {}

DemoPlayer::Step DemoPlayer::show(int64_t n) {
  DemoFrame next = demo_frame(demo_, meshes_, n);
  Step step = Step::Drawn;
  if (shown_ && same_geometry(next, last_)) {
    step = next.palette == last_.palette ? Step::Skipped : Step::Presented;
  } else {
    render_scene(next.items, next.background, *frame_, *depth_, work_,
                 SceneSkips{.bounds = true, .relight = true, .background = true});
  }
  Counts& c = counts_[next.part < 0 ? demo_.parts.size() : static_cast<size_t>(next.part)];
  ++(step == Step::Drawn ? c.drawn : step == Step::Presented ? c.presented : c.skipped);
  last_ = std::move(next);
  shown_ = true;
  return step;
}

uint64_t DemoPlayer::hash() const {
  // FNV-1a over the indices, then the palette's colours: a fade changes only the latter.
  uint64_t h = 0xcbf29ce484222325u;
  for (uint8_t v : frame_->pixels) h = (h ^ v) * 0x100000001b3u;
  for (const Rgb& c : last_.palette.colors)
    for (uint8_t v : {c.r, c.g, c.b}) h = (h ^ v) * 0x100000001b3u;
  return h;
}

std::string DemoPlayer::explain() const {
  std::ostringstream out;
  out << demo_.parts.size() << (demo_.parts.size() == 1 ? " part, " : " parts, ") << demo_.frames << " frames at "
      << demo_.clock.rate << " a second\n";
  for (size_t p = 0; p <= demo_.parts.size(); ++p) {
    const Counts& c = counts_[p];
    if (p == demo_.parts.size() && c.drawn + c.presented + c.skipped == 0) break;
    out << (p < demo_.parts.size() ? "part " + std::to_string(p + 1) + " (" + demo_.parts[p].name + ")" : "gaps")
        << ": " << c.drawn << " drawn, " << c.presented << " re-presented with a new palette only, " << c.skipped
        << " skipped (the same as the frame before)\n";
  }
  return out.str();
}

int render_demo(const RenderDemo& r) {
  Warnings warnings;
  DemoPlayer player(r.path, warnings);
  print_warnings(warnings);
  const int64_t frames = player.demo().frames;
  if (r.frame >= frames)
    throw std::invalid_argument("--frame " + std::to_string(r.frame) + ": " + r.path + " has frames 0.." +
                                std::to_string(frames - 1));
  std::string hashes;
  if (!r.hashes.empty() || r.explain) {
    // The whole demo in order, as a player shows it.
    for (int64_t n = 0; n < frames; ++n) {
      player.show(n);
      char line[48];
      std::snprintf(line, sizeof line, "%" PRId64 " %016" PRIx64 "\n", n, player.hash());
      hashes += line;
    }
    if (r.explain) std::cout << player.explain();
  }
  // Frame N on its own (a fresh player: nothing carried over from other frames).
  DemoPlayer alone(r.path, warnings);
  alone.show(r.frame);
  if (r.hash) std::printf("%" PRId64 " %016" PRIx64 "\n", r.frame, alone.hash());
  OutputFiles outputs;  // all of them, or none
  if (!r.hashes.empty()) outputs.add(r.hashes, hashes);
  if (!r.out.empty()) outputs.add(r.out, encode_png(alone.frame(), alone.palette()));
  if (!r.indices.empty()) outputs.add(r.indices, index_bytes(alone.frame()));
  outputs.commit();
  for (const std::string& path : {r.hashes, r.out, r.indices})
    if (!path.empty()) std::cout << "wrote " << path << '\n';
  return kExitOk;
}

}  // namespace mode13::app
