// Several objects into one frame. In: SceneItems (each a mesh and its DrawParams) and the
// SceneSkips allowed. Out: the frame cleared once (or not, where the last frame was covered
// and this one is too), the depth buffer shared by every object that needs it, the stats
// summed. Guarantees: each skip leaves the frame byte for byte as drawing everything would,
// and a scene of one object draws what render_frame draws.
#include <stdexcept>

#include "stages.hpp"

namespace mode13 {

bool scene_uses_depth_test(const Mesh& mesh, const DrawParams& params, size_t objects) {
  if (params.depth_test == DepthTest::Auto && objects > 1) return true;
  return uses_depth_test(mesh, params);
}

namespace {

// render_scene's drawing, over whatever the frame holds (the depth buffer cleared first
// when any object uses it).
DrawStats draw_scene(std::span<const SceneItem> items, Frame& frame, DepthBuffer& depth,
                     Workspace& work, const SceneSkips& skips) {
  bool any_depth = false;
  for (const SceneItem& item : items)
    any_depth = any_depth || scene_uses_depth_test(*item.mesh, item.params, items.size());
  if (any_depth) depth.clear();
  if (skips.relight && work.shade_cache.size() < items.size()) work.shade_cache.resize(items.size());
  DrawStats total;
  for (size_t k = 0; k < items.size(); ++k) {
    const SceneItem& item = items[k];
    DrawParams params = item.params;
    params.depth_test = scene_uses_depth_test(*item.mesh, params, items.size()) ? DepthTest::On
                                                                                 : DepthTest::Off;
    const Bounds bounds = skips.bounds ? object_bounds(*item.mesh, params) : Bounds::Crossing;
    if (bounds == Bounds::Outside) continue;
    ShadeCache* cache = skips.relight ? &work.shade_cache[k] : nullptr;
    const DrawStats s = detail::draw_mesh_checked(*item.mesh, params, frame, depth, work,
                                          bounds == Bounds::Inside, cache);
    total.drawn += s.drawn;
    total.culled += s.culled;
    total.clipped_away += s.clipped_away;
    total.shades_reused += s.shades_reused;
    total.covered = total.covered || s.covered;
  }
  return total;
}

}  // namespace

DrawStats render_scene(std::span<const SceneItem> items, uint8_t background, Frame& frame,
                       DepthBuffer& depth, Workspace& work, const SceneSkips& skips) {
  work.thread.claim("render_scene");
  for (const SceneItem& item : items) {
    if (item.mesh == nullptr) throw std::invalid_argument("SceneItem: no mesh");
    check_draw_params(*item.mesh, item.params);
  }
  const bool skip_clear = skips.background && work.last_frame_covered;
  if (!skip_clear) frame.clear(background);
  DrawStats stats = draw_scene(items, frame, depth, work, skips);
  if (skip_clear && !stats.covered) {  // the guess was wrong: draw the frame again, cleared
    frame.clear(background);
    const int reused = stats.shades_reused;  // (the second draw reuses the first's shades)
    stats = draw_scene(items, frame, depth, work, skips);
    stats.shades_reused = reused;
    stats.redrawn = true;
  }
  stats.clear_skipped = skip_clear && !stats.redrawn;
  work.last_frame_covered = stats.covered;
  return stats;
}

}  // namespace mode13
