// clock.cpp — a demo's frames and its music's sample frames (music.hpp, "Clock"): integer
// arithmetic alone, apart from libopenmpt, so that the browser build, which has no
// libopenmpt, keeps its frames to its sound with the same two functions.
#include "mode13/music.hpp"

namespace mode13 {

int64_t music_frame(const DemoClock& clock, int64_t sample) {
  return sample * clock.rate / kMusicRate;
}

int64_t frame_sample(const DemoClock& clock, int64_t frame) {
  // The least p with p * rate / kMusicRate >= frame: ceil(frame * kMusicRate / rate).
  return (frame * kMusicRate + clock.rate - 1) / clock.rate;
}

}  // namespace mode13
