#!/usr/bin/env bash
# The library as an outside project sees it: installs the build into a scratch prefix, checks
# that nothing installed names the build or source tree, then builds tests/consumer against
# the prefix twice — with find_package(mode13) and with `pkg-config --cflags --libs mode13` —
# and runs both, and the installed `mode13 render`.
#   run.sh BUILD_DIR WORK_DIR [SANITIZE]   (SANITIZE ON: the consumer gets the sanitizer flags)
set -euo pipefail
build=${1:?usage: run.sh BUILD_DIR WORK_DIR [SANITIZE]}
work=${2:?}
sanitize=${3:-OFF}
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
build=$(cd "$build" && pwd)
flags=()
[[ $sanitize == ON ]] && flags=(-fsanitize=address,undefined -fno-sanitize-recover=all)

rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null

# Nothing installed may name a path of the machine that built it: no text file (the CMake
# package, mode13.pc, headers) and no string the executable holds (its debug information
# may name the sources; a Debug build's assert messages do, so that build skips this).
if grep -rlIF -e "$src" -e "$build" "$prefix"; then
  echo "FAIL: the files above name the source or build tree"; exit 1
fi
if [[ $sanitize != ON ]]; then
  objcopy -O binary --only-section=.rodata "$prefix/bin/mode13" "$work/rodata"
  if grep -qF -e "$src" -e "$build" "$work/rodata"; then
    echo "FAIL: bin/mode13 holds a path of the source or build tree"; exit 1
  fi
fi
for f in bin/mode13 include/mode13/mode13.hpp include/mode13/version.hpp \
         include/mode13/platform/window.hpp share/mode13/l_prism.obj share/mode13/palettes/default.toml \
         share/mode13/colour_cube.mtl share/mode13/scenes/colours.toml \
         lib/cmake/mode13/mode13Config.cmake lib/cmake/mode13/mode13ConfigVersion.cmake \
         lib/cmake/mode13/mode13Targets.cmake lib/pkgconfig/mode13.pc lib/libmode13_core.a; do
  [[ -e $prefix/$f ]] || { echo "FAIL: $f not installed"; exit 1; }
done

# find_package(mode13)
cmake -S "$here" -B "$work/cmake-build" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_CXX_FLAGS="${flags[*]}" >/dev/null
cmake --build "$work/cmake-build" >/dev/null
"$work/cmake-build/consumer" "$work/cmake.png"

# pkg-config (the system's .pc files for the dependencies, the prefix's for mode13)
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
pc_flags=$(pkg-config --cflags --libs mode13)
echo "pkg-config --cflags --libs mode13: $pc_flags"
# shellcheck disable=SC2086
c++ "${flags[@]}" "$here/consumer.cpp" -o "$work/pc-consumer" $pc_flags
"$work/pc-consumer" "$work/pkg-config.png"
cmp "$work/cmake.png" "$work/pkg-config.png"

# The installed executable, run from elsewhere.
(cd "$work" && "$prefix/bin/mode13" render --indices "$work/render.raw" --out "$work/render.png")
[[ $(stat -c %s "$work/render.raw") == 64000 ]] || { echo "FAIL: render.raw is not 64000 bytes"; exit 1; }
# An installed scene file with its installed meshes and materials.
"$prefix/bin/mode13" render --scene "$prefix/share/mode13/scenes/colours.toml" --indices "$work/colours.raw"
[[ $(stat -c %s "$work/colours.raw") == 64000 ]] || { echo "FAIL: colours.raw is not 64000 bytes"; exit 1; }
echo "consumer: find_package, pkg-config and the installed mode13 render all work"
