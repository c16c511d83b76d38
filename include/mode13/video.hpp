#pragma once
// mode13/video.hpp — frames and their sound to a video file through ffmpeg's libraries
// (libavformat, libavcodec, libswscale): `mode13 capture --demo DEMO.toml --out FILE.mp4`
// (docs/demos.md, "Video").
//
// CONVENTIONS
//   Formats  by the path's extension, in any case:
//              .mp4   H.264 (libx264, yuv420p) and AAC
//              .webm  VP9 (libvpx-vp9, yuv420p) and Opus
//              .mkv   lossless: FFV1 in bgr0, which decodes to exactly the frames' RGB, and
//                     FLAC in s16, which decodes to exactly the samples given
//            The lossy two are BT.709, limited range, and say so in the file.
//   Pictures a Frame with its Palette, scaled by aspect.hpp's rule to width x height, which
//            must be 320k x 240k (Aspect::Display4x3) or 320k x 200k (Aspect::Square) for
//            k = 1..kMaxVideoScale: each frame pixel is a block of whole output pixels, k wide
//            and (for 4:3) 1.2k tall on average.
//   Time     frames at `rate` a second, frame f from f / rate s. The sound, when there is
//            some, is kMusicRate stereo int16, left then right (music.hpp's): frame f carries
//            exactly the sample frames frame_sample(f) .. frame_sample(f + 1) of a DemoClock at
//            `rate` (music.hpp), so the sound lasts as long as the pictures, to the sample.
//   Files    written to a temporary beside the path, renamed into place by finish()
//            (OutputFiles, files.hpp: a FIFO or device is written through by finish()). A
//            path that cannot be written, a full disk: IoError "PATH: cannot write: …" and
//            nothing left behind; destruction without finish() removes the temporary.
//   Same bytes  the same frames and sound give the same file on every run, with the same
//            ffmpeg libraries: the encoders run on one thread and everything is bit-exact
//            (no library versions, dates or random IDs in the file).
//   Log      ffmpeg's own messages are turned down to its errors (av_log_set_level, for the
//            whole program) when the first VideoWriter opens, unless the program has set a
//            level of its own: x264 and libvpx report their settings otherwise.
//   Errors   misuse: std::invalid_argument (a size, a rate, an extension, a sample count),
//            std::logic_error (a frame after finish(), finish() twice or with no frame);
//            an encoder missing from this ffmpeg, or failing: IoError naming the path.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "mode13/aspect.hpp"
#include "mode13/frame.hpp"
#include "mode13/palette.hpp"

namespace mode13 {

enum class VideoFormat { Mp4, WebM, Mkv };

// The largest scale k (3840 pixels wide, the capture's limit of 4096 on a side).
inline constexpr int kMaxVideoScale = 12;
inline constexpr int kMaxVideoRate = 1000;  // frames a second (a demo's most, timeline.hpp)

// The format of `path` by its extension; std::invalid_argument naming the path and the
// three extensions otherwise.
VideoFormat video_format(const std::string& path);
// The aspect of a video of width x height; std::invalid_argument naming the size and the
// sizes allowed otherwise.
Aspect video_aspect(int width, int height);
// The video of `aspect` at scale k: 320k x 240k or 320k x 200k.
constexpr int video_width(int scale) { return kFrameWidth * scale; }
constexpr int video_height(Aspect aspect, int scale) {
  return aspect == Aspect::Display4x3 ? kFrameWidth * scale * 3 / 4 : kFrameHeight * scale;
}

struct VideoOptions {
  int width = video_width(4), height = video_height(Aspect::Display4x3, 4);  // 1280x960
  int rate = 70;       // frames a second, 1..kMaxVideoRate
  bool sound = false;  // a sound track: every frame carries its samples
};

class VideoWriter {
 public:
  // Opens the encoders and the temporary beside `path` (IoError if it cannot be written).
  VideoWriter(const std::string& path, const VideoOptions& options);
  ~VideoWriter();  // without finish(): the temporary is removed
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  const std::string& path() const;
  VideoFormat format() const;
  const VideoOptions& options() const;
  int64_t frames() const;  // added so far

  // The number of int16 values frame `frame` carries: 2 * (frame_sample(frame + 1) -
  // frame_sample(frame)) with sound, else 0.
  size_t samples_for(int64_t frame) const;
  // Appends the next frame (number frames()) and its sound: `samples` holds exactly
  // samples_for(frames()) values (std::invalid_argument otherwise).
  void add_frame(const Frame& frame, const Palette& palette, std::span<const int16_t> samples = {});
  // Ends the streams and puts the file in place.
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mode13
