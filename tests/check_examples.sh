#!/usr/bin/env bash
# Runs one example as a user would and checks what it made (examples/).
#   check_examples.sh hello_frame HELLO_FRAME MODE13 WORK
#       its PNG is byte for byte `mode13 render --yaw 30`'s (the same defaults, the same frame)
#   check_examples.sh ci_check CI_CHECK MODE13 WORK EXPECTED.raw
#       passes on the stored frame, which is `mode13 render`'s of the same scene, and fails
#       (exit 1) on a copy with one byte changed
#   check_examples.sh timeline TIMELINE MODE13 WORK DEMO.toml
#       its frame 700 is byte for byte `mode13 render --demo --frame 700`'s
#   check_examples.sh demo_video DEMO_VIDEO MODE13 WORK DEMO.toml
#       its lossless MKV at 320x240 is byte for byte `mode13 capture --demo`'s (the same
#       frames, the same music, the same encoder settings)
#   check_examples.sh own_loop OWN_LOOP MESH.obj
#       in an Xvfb of its own, the window loop ends by itself after --frames 35, no faster
#       than 70 frames a second (the main loop's limiter: 35 frames take at least 34/70 s);
#       Enter typed into the window (xdotool, when installed) switches it to flat shading
set -euo pipefail
example=${1:?usage: see the comment at the top}
case $example in
  hello_frame)
    exe=$2 mode13=$3 work=$4
    rm -rf "$work" && mkdir -p "$work" && cd "$work"
    "$exe" hello.png
    "$mode13" render --yaw 30 --out render.png >/dev/null
    cmp hello.png render.png
    echo "hello_frame: hello.png is mode13 render's frame" ;;
  ci_check)
    exe=$2 mode13=$3 work=$4 expected=$5
    rm -rf "$work" && mkdir -p "$work" && cd "$work"
    "$mode13" render --shape sphere --shading flat --yaw 20 --light -2,2,0 --ramp 4 \
      --indices render.raw >/dev/null
    cmp "$expected" render.raw
    "$exe" "$expected" actual.raw
    cmp actual.raw render.raw
    cp "$expected" broken.raw
    printf '\x07' | dd of=broken.raw bs=1 seek=32160 conv=notrunc status=none
    if "$exe" broken.raw 2>err.txt; then echo "FAIL: ci_check passed a changed frame"; exit 1; fi
    grep -q 'pixel (160, 100)' err.txt || { echo "FAIL: no pixel named:"; cat err.txt; exit 1; }
    echo "ci_check: passes the stored frame, fails a changed one" ;;
  timeline)
    exe=$2 mode13=$3 work=$4 demo=$5
    rm -rf "$work" && mkdir -p "$work" && cd "$work"
    "$exe" "$demo" frame >/dev/null
    "$mode13" render --demo "$demo" --frame 700 --out render.png >/dev/null
    cmp frame-0700.png render.png
    [[ $(ls frame-*.png | wc -l) == 20 ]] || { echo "FAIL: not a frame a second of the 20 s demo"; exit 1; }
    echo "timeline: frame 700 is mode13 render --demo's, and 20 frames were written" ;;
  demo_video)
    exe=$2 mode13=$3 work=$4 demo=$5
    rm -rf "$work" && mkdir -p "$work" && cd "$work"
    "$exe" "$demo" example.mkv 1
    "$mode13" capture --demo "$demo" --size 320x240 --out capture.mkv >/dev/null
    cmp example.mkv capture.mkv
    echo "demo_video: its video is mode13 capture --demo's, byte for byte" ;;
  own_loop)
    exe=$2 mesh=$3
    out=$(xvfb-run -a -s "-screen 0 1280x1024x24" "$exe" "$mesh" --frames 35)
    echo "$out"
    [[ $out == *"own_loop: 35 frames in "* ]] || { echo "FAIL: own_loop did not draw its 35 frames"; exit 1; }
    seconds=${out##*frames in }
    seconds=${seconds% s}
    awk -v s="$seconds" 'BEGIN { exit !(s >= 34 / 70) }' ||
      { echo "FAIL: 35 frames in $seconds s, faster than 70 a second"; exit 1; }
    if command -v xdotool >/dev/null; then
      # shellcheck disable=SC2016
      out=$(xvfb-run -a -s "-screen 0 1280x1024x24" bash -c '
        "$0" "$1" --frames 210 & pid=$!
        xdotool search --sync --name "^mode13: own loop$" sleep 0.5 key --window %1 Return >/dev/null
        wait $pid' "$exe" "$mesh")
      echo "$out"
      [[ $out == *"own_loop: shading flat"* ]] || { echo "FAIL: Enter did not switch the shading"; exit 1; }
    fi
    ;;
  *) echo "unknown example $example"; exit 2 ;;
esac
