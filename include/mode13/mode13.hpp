#pragma once
// mode13/mode13.hpp — every public header of the engine in one include.
//   mode13::core       fixed.hpp angle.hpp vec.hpp frame.hpp aspect.hpp mesh.hpp quality.hpp
//                      raster.hpp pipeline.hpp track.hpp (the per-frame pipeline, integer only)
//   mode13::load       units.hpp demo.hpp data.hpp (the library in units: models, scenes,
//                      the renderer, the data folder); mesh_data.hpp files.hpp obj.hpp
//                      materials.hpp shapes.hpp prepare.hpp palette.hpp palette_effects.hpp
//                      ramp_spec.hpp live_palette.hpp scene.hpp scene_file.hpp timeline.hpp
//   mode13::io         image_io.hpp (PNG and raw frames)
//   mode13::reference  reference.hpp error_metrics.hpp measure.hpp (double precision)
//   mode13::platform   present.hpp platform/window.hpp platform/loop.hpp platform/offscreen.hpp
//                      platform/gif.hpp platform/overlay.hpp platform/audio.hpp (absent from a build
//                      without the platform layer)
//   mode13::music      music.hpp (a demo's music: tracker modules, libopenmpt; with the platform layer)
//   mode13::video      video.hpp (frames and their sound to MP4, WebM or MKV, ffmpeg's libraries;
//                      with the platform layer)
// Link the targets whose headers you use; docs/guide.md describes each.
#include "mode13/version.hpp"

#include "mode13/angle.hpp"
#include "mode13/aspect.hpp"
#include "mode13/fixed.hpp"
#include "mode13/frame.hpp"
#include "mode13/mesh.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/quality.hpp"
#include "mode13/raster.hpp"
#include "mode13/track.hpp"
#include "mode13/vec.hpp"

#include "mode13/data.hpp"
#include "mode13/demo.hpp"
#include "mode13/files.hpp"
#include "mode13/live_palette.hpp"
#include "mode13/materials.hpp"
#include "mode13/mesh_data.hpp"
#include "mode13/obj.hpp"
#include "mode13/palette.hpp"
#include "mode13/palette_effects.hpp"
#include "mode13/prepare.hpp"
#include "mode13/ramp_spec.hpp"
#include "mode13/scene.hpp"
#include "mode13/scene_file.hpp"
#include "mode13/shapes.hpp"
#include "mode13/timeline.hpp"
#include "mode13/units.hpp"

#include "mode13/image_io.hpp"

#include "mode13/error_metrics.hpp"
#include "mode13/measure.hpp"
#include "mode13/reference.hpp"

#if __has_include("mode13/present.hpp")
#include "mode13/platform/audio.hpp"
#include "mode13/platform/gif.hpp"
#include "mode13/platform/loop.hpp"
#include "mode13/platform/offscreen.hpp"
#include "mode13/platform/overlay.hpp"
#include "mode13/platform/window.hpp"
#include "mode13/present.hpp"
#endif
#if __has_include("mode13/music.hpp") && __has_include("mode13/present.hpp")
#include "mode13/music.hpp"
#include "mode13/video.hpp"
#endif
