#!/usr/bin/env bash
# The Debian packages, as a user installs them: builds mode13 and mode13-dev with CPack from
# the build tree, checks their control fields (names, version, the declared dependencies,
# each a real Debian package: mode13-dev on mode13 and the -dev packages) and their files
# (all under /usr, none in both, the run-time files in mode13, headers, libraries, the CMake
# package, mode13.pc and the examples in mode13-dev), then unpacks both into a scratch root
# (dpkg -x: what dpkg -i installs, without installing) and, against that root alone:
#   - runs its mode13 (render, a scene, bench on a run-time file it must find);
#   - builds tests/consumer with find_package(mode13) and with pkg-config, and checks that
#     every file of the system either build found belongs to a package in the Depends of
#     mode13-dev or theirs (so a machine with only those installed builds it too);
#   - builds the installed examples (share/doc/mode13-dev/examples) and runs two;
#   - compiles the program of the installed docs/guide.md ("A program of your own") with
#     pkg-config and with find_package, runs it in an empty folder and decodes its GIF.
#   check_package.sh BUILD_DIR WORK_DIR VERSION
set -euo pipefail
build=${1:?usage: check_package.sh BUILD_DIR WORK_DIR VERSION}
work=${2:?}
version=${3:?}
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
work=$(cd "$work" && pwd)
fail() { echo "FAIL: $*"; exit 1; }

cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work" >/dev/null
runtime=$(ls "$work"/mode13_*.deb 2>/dev/null || true)
dev=$(ls "$work"/mode13-dev_*.deb 2>/dev/null || true)
[[ -f $runtime && -f $dev ]] || fail "expected mode13_*.deb and mode13-dev_*.deb in $work: $(ls "$work")"
(($(ls "$work"/*.deb | wc -l) == 2)) || fail "more than two packages: $(ls "$work"/*.deb)"
echo "packages: $(basename "$runtime") $(basename "$dev")"

field() { dpkg-deb -f "$1" "$2"; }
names_of() { tr ',|' '\n\n' <<<"$1" | sed 's/ *(.*//; s/:any//; s/ //g' | grep -v '^$'; }
for deb in "$runtime" "$dev"; do
  [[ $(field "$deb" Version) == "$version" ]] || fail "$(basename "$deb"): Version is '$(field "$deb" Version)'"
  [[ -n $(field "$deb" Maintainer) ]] || fail "$(basename "$deb"): no Maintainer"
done
[[ $(field "$runtime" Package) == mode13 ]] || fail "Package is '$(field "$runtime" Package)'"
[[ $(field "$dev" Package) == mode13-dev ]] || fail "Package is '$(field "$dev" Package)'"
runtime_depends=$(field "$runtime" Depends)
dev_depends=$(field "$dev" Depends)
echo "mode13 Depends: $runtime_depends"
echo "mode13-dev Depends: $dev_depends"
for dep in libglfw3 libosmesa6 libpng16-16 libgif7 libtomlplusplus3 libstdc++6 libavformat59 libavcodec59 libswscale6; do
  names_of "$runtime_depends" | grep -qxF "$dep" || fail "mode13's Depends lacks $dep"
done
grep -qF "mode13 (= $version)" <<<"$dev_depends" || fail "mode13-dev does not depend on mode13 (= $version)"
for dep in libpng-dev libtomlplusplus-dev libglfw3-dev libgif-dev libavformat-dev libavcodec-dev libswscale-dev; do
  names_of "$dev_depends" | grep -qxF "$dep" || fail "mode13-dev's Depends lacks $dep"
done
# Every declared dependency (but mode13 itself) is a package Debian has (tools/setup
# installs them here).
while read -r name; do
  [[ $name == mode13 ]] && continue
  dpkg-query -W "$name" >/dev/null 2>&1 || fail "$name is not a known package"
done < <(names_of "$runtime_depends, $dev_depends")

runtime_files=$(dpkg-deb -c "$runtime" | awk '$1 !~ /^d/ {print $6}')
dev_files=$(dpkg-deb -c "$dev" | awk '$1 !~ /^d/ {print $6}')
if grep -v '^\./usr/' <<<"$runtime_files$dev_files"; then fail "the files above lie outside /usr"; fi
both=$(comm -12 <(sort <<<"$runtime_files") <(sort <<<"$dev_files"))
[[ -z $both ]] || fail "in both packages: $both"
for f in ./usr/bin/mode13 ./usr/share/mode13/l_prism.obj ./usr/share/mode13/palettes/default.toml \
         ./usr/share/mode13/colour_cube.mtl ./usr/share/mode13/scenes/colours.toml \
         ./usr/share/mode13/music/intro.mod \
         ./usr/share/doc/mode13/docs/guide.md; do
  grep -qxF "$f" <<<"$runtime_files" || fail "$f is not in mode13"
done
for f in ./usr/include/mode13/mode13.hpp ./usr/include/mode13/version.hpp ./usr/include/mode13/demo.hpp \
         ./usr/share/doc/mode13-dev/examples/CMakeLists.txt ./usr/share/doc/mode13-dev/examples/own_loop.cpp; do
  grep -qxF "$f" <<<"$dev_files" || fail "$f is not in mode13-dev"
done
grep -qE '^\./usr/lib/.*cmake/mode13/mode13Config\.cmake$' <<<"$dev_files" || fail "no mode13Config.cmake in mode13-dev"
grep -qE '^\./usr/lib/.*pkgconfig/mode13\.pc$' <<<"$dev_files" || fail "no mode13.pc in mode13-dev"
grep -qE '^\./usr/lib/.*libmode13_core\.a$' <<<"$dev_files" || fail "no libmode13_core.a in mode13-dev"
if grep -E '^\./usr/(include|lib)/' <<<"$runtime_files"; then fail "mode13 holds the development files above"; fi

root=$work/root
dpkg -x "$runtime" "$root"
dpkg -x "$dev" "$root"
cd "$work"
"$root/usr/bin/mode13" --version
"$root/usr/bin/mode13" render --indices "$work/render.raw"
[[ $(stat -c %s "$work/render.raw") == 64000 ]] || fail "render.raw is not 64000 bytes"
"$root/usr/bin/mode13" render --scene "$root/usr/share/mode13/scenes/colours.toml" --indices "$work/colours.raw"
[[ $(stat -c %s "$work/colours.raw") == 64000 ]] || fail "colours.raw is not 64000 bytes"
"$root/usr/bin/mode13" bench --quick --scenes l_prism --no-llvmpipe >"$work/bench.txt" 2>"$work/bench.err"
grep -q l_prism "$work/bench.txt" || fail "bench printed no l_prism row"

# The packages the Depends of both bring, recursively (as installed here).
declare -A closure=()
queue=()
while read -r name; do queue+=("$name"); done < <(names_of "$runtime_depends, $dev_depends")
while ((${#queue[@]})); do
  p=${queue[0]}
  queue=("${queue[@]:1}")
  [[ -n ${closure[$p]:-} ]] && continue
  closure[$p]=1
  deps=$(dpkg-query -W -f='${Depends}, ${Pre-Depends}' "$p" 2>/dev/null || true)
  while read -r d; do [[ -n $d && -z ${closure[$d]:-} ]] && queue+=("$d"); done < <(names_of "$deps")
done
# A file of the system that a build of the consumer found: its package must be in there.
owned_by_depends() {
  local file=$1 why=$2 owner
  [[ $file == "$root"/* ]] && return 0
  # The file as found (a -dev package's libX.so link), else what it resolves to (merged /usr).
  owner=$(dpkg -S "$file" 2>/dev/null | head -1 | cut -d: -f1) ||
    owner=$(dpkg -S "$(readlink -f "$file")" 2>/dev/null | head -1 | cut -d: -f1) || true
  [[ -n $owner ]] || fail "$why: $file belongs to no package"
  [[ -n ${closure[$owner]:-} ]] || fail "$why: $file is $owner's, which the Depends do not bring"
}

# find_package(mode13) from the scratch root.
cmake -S "$here/consumer" -B "$work/cmake-build" -DCMAKE_PREFIX_PATH="$root/usr" >/dev/null
cmake --build "$work/cmake-build" >/dev/null
"$work/cmake-build/consumer" "$work/cmake.png"
found=0
while IFS='=' read -r key value; do
  [[ -z $value || $value == *NOTFOUND || $key == CMAKE_* || $key == *mode13* ]] && continue
  if [[ $key == *_DIR:PATH && -d $value ]]; then
    for f in "$value"/*Config.cmake "$value"/*-config.cmake; do
      [[ -f $f ]] && { owned_by_depends "$f" "find_package: $key"; found=$((found + 1)); }
    done
  elif [[ $key == *:FILEPATH && -f $value && $value == *.so* ]]; then
    owned_by_depends "$value" "find_package: $key"
    found=$((found + 1))
  fi
done < <(grep -E '^[A-Za-z0-9_]+:(PATH|FILEPATH)=' "$work/cmake-build/CMakeCache.txt")
((found >= 4)) || fail "find_package: only $found dependency files found in the consumer's cache"

# pkg-config from the scratch root (the system's .pc files for the dependencies).
export PKG_CONFIG_PATH=$root/usr/lib/pkgconfig
pc_flags=$(pkg-config --cflags --libs mode13)
echo "pkg-config --cflags --libs mode13: $pc_flags"
while read -r module _; do
  [[ -n $module ]] || continue
  owned_by_depends "$(pkg-config --path "$module")" "pkg-config: $module"
done < <(pkg-config --print-requires mode13)
# shellcheck disable=SC2086
c++ "$here/consumer/consumer.cpp" -o "$work/pc-consumer" $pc_flags
"$work/pc-consumer" "$work/pkg-config.png"
cmp "$work/cmake.png" "$work/pkg-config.png"
[[ $(pkg-config --variable=pkgdatadir mode13) -ef $root/usr/share/mode13 ]] ||
  fail "pkg-config's pkgdatadir is not the installed share/mode13"

# The installed examples, built against the package.
cmake -S "$root/usr/share/doc/mode13-dev/examples" -B "$work/examples" -DCMAKE_PREFIX_PATH="$root/usr" >/dev/null
cmake --build "$work/examples" >/dev/null
(cd "$work" && "$work/examples/hello_frame" "$work/hello.png" >/dev/null)
"$root/usr/bin/mode13" render --yaw 30 --out "$work/hello-render.png" >/dev/null
cmp "$work/hello.png" "$work/hello-render.png"
c++ "$here/consumer/gif_info.cpp" -o "$work/gif_info" -lgif
"$work/examples/palette_effects" "$work/effects.gif" >/dev/null
[[ $("$work/gif_info" "$work/effects.gif") == "640x480 48 "* ]] || fail "palette_effects' GIF: $("$work/gif_info" "$work/effects.gif")"

# The guide's program, taken from the installed guide: the C++ block after its marker line.
guide=$root/usr/share/doc/mode13/docs/guide.md
awk '/^<!-- a program of your own -->$/ { marked = 1; next }
     marked && /^```cpp$/ { inside = 1; next }
     inside && /^```$/ { exit }
     inside { print }' "$guide" >"$work/guide_program.cpp"
lines=$(wc -l <"$work/guide_program.cpp")
((lines > 10)) || fail "no program found after the marker in docs/guide.md"
((lines < 60)) || fail "the guide's program has $lines lines (under 60 promised)"
# shellcheck disable=SC2086
c++ "$work/guide_program.cpp" -o "$work/guide-pc" $pc_flags
mkdir -p "$work/guide-cmake" "$work/run-pc" "$work/run-cmake"
cp "$work/guide_program.cpp" "$work/guide-cmake/spin_fade.cpp"
cat >"$work/guide-cmake/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.25)
project(spin_fade LANGUAGES CXX)
find_package(mode13 0.1 REQUIRED)
add_executable(spin_fade spin_fade.cpp)
target_link_libraries(spin_fade PRIVATE mode13::io mode13::platform)
EOF
cmake -S "$work/guide-cmake" -B "$work/guide-cmake/build" -DCMAKE_PREFIX_PATH="$root/usr" >/dev/null
cmake --build "$work/guide-cmake/build" >/dev/null
(cd "$work/run-pc" && "$work/guide-pc")
(cd "$work/run-cmake" && "$work/guide-cmake/build/spin_fade")
info=$("$work/gif_info" "$work/run-pc/spin_fade.gif")
echo "the guide's program ($lines lines): spin_fade.gif is $info"
[[ $info =~ ^640x480\ 60\ ([0-9]+)$ ]] || fail "the guide's GIF is not 60 frames of 640x480: $info"
((BASH_REMATCH[1] >= 20)) || fail "the guide's last frame has only ${BASH_REMATCH[1]} colours"
cmp "$work/run-pc/spin_fade.gif" "$work/run-cmake/spin_fade.gif"

# The guide's "a frame's life": its lines as the body of main, with the includes it names.
awk '/^<!-- a frame.s life -->$/ { marked = 1; next }
     marked && /^```cpp$/ { inside = 1; next }
     inside && /^```$/ { exit }
     inside { print }' "$guide" >"$work/life_body.cpp"
life_lines=$(wc -l <"$work/life_body.cpp")
((life_lines >= 5 && life_lines <= 10)) || fail "the guide's frame's life has $life_lines lines (ten promised)"
{
  echo '#include <mode13/mode13.hpp>'
  echo 'using namespace mode13;'
  echo 'using namespace mode13::literals;'
  echo 'int main() {'
  cat "$work/life_body.cpp"
  echo '}'
} >"$work/life.cpp"
# shellcheck disable=SC2086
c++ "$work/life.cpp" -o "$work/life" $pc_flags
mkdir -p "$work/run-life"
(cd "$work/run-life" && "$work/life")
[[ $(file -b "$work/run-life/cube.png") == "PNG image data, 640 x 480"* ]] ||
  fail "the frame's life wrote no 640x480 PNG: $(file -b "$work/run-life/cube.png" 2>&1)"
echo "the guide's frame's life ($life_lines lines): cube.png is a 640x480 PNG"
echo "packages: fields, contents, the unpacked mode13, both consumers, the examples and the guide's program all good"
