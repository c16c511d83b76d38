#!/usr/bin/env bash
# mode13 does not link ffmpeg's libraries or SDL2: it opens them when a video is written or
# a sound device opened (src/video/ffmpeg.hpp, src/platform/audio_sdl.cpp), since loading
# them at start cost every run ~50 ms (a one-frame render took 75 ms where it takes 21).
#   check_lazy_libraries.sh MODE13_EXE
set -euo pipefail
needed=$(readelf -d "${1:?usage: check_lazy_libraries.sh MODE13_EXE}" | grep -F '(NEEDED)')
if grep -E 'lib(avformat|avcodec|avutil|swscale|SDL2)' <<<"$needed"; then
  echo "FAIL: $1 links the libraries above, which it should open only when used"
  exit 1
fi
echo "ok: $(wc -l <<<"$needed") shared libraries needed, none of ffmpeg's nor SDL2"
