#!/usr/bin/env bash
# The Debian package: builds it with CPack from the build tree, checks its control fields
# (name, version, maintainer, the declared run-time dependencies, each a real Debian
# package), that every file lies under /usr and the ones a user needs are there, then
# unpacks it into a scratch root (dpkg -x, no installation) and runs that mode13 — render,
# and bench on l_prism.obj, which it must find among the package's own run-time files.
#   check_package.sh BUILD_DIR WORK_DIR VERSION
set -euo pipefail
build=${1:?usage: check_package.sh BUILD_DIR WORK_DIR VERSION}
work=${2:?}
version=${3:?}
rm -rf "$work"
mkdir -p "$work"
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work" >/dev/null
debs=("$work"/*.deb)
[[ ${#debs[@]} == 1 && -f ${debs[0]} ]] || { echo "FAIL: expected one .deb in $work"; exit 1; }
deb=${debs[0]}
echo "package: $(basename "$deb")"

field() { dpkg-deb -f "$deb" "$1"; }
[[ $(field Package) == mode13 ]] || { echo "FAIL: Package is '$(field Package)'"; exit 1; }
[[ $(field Version) == "$version" ]] || { echo "FAIL: Version is '$(field Version)'"; exit 1; }
[[ -n $(field Maintainer) ]] || { echo "FAIL: no Maintainer"; exit 1; }
depends=$(field Depends)
echo "Depends: $depends"
names=$(tr ',' '\n' <<<"$depends" | sed 's/ *(.*//; s/ //g')
for dep in libglfw3 libosmesa6 libpng16-16 libgif7 libtomlplusplus3 libstdc++6; do
  grep -qxF "$dep" <<<"$names" || { echo "FAIL: Depends lacks $dep"; exit 1; }
done
# Every declared dependency is a package Debian has (installed here by tools/setup).
while read -r name; do
  dpkg-query -W "$name" >/dev/null 2>&1 || { echo "FAIL: $name is not a known package"; exit 1; }
done <<<"$names"

contents=$(dpkg-deb -c "$deb" | awk '{print $6}')
if grep -v '^\./usr/' <<<"$contents" | grep -v '^\./$'; then
  echo "FAIL: the files above lie outside /usr"; exit 1
fi
for f in ./usr/bin/mode13 ./usr/share/mode13/l_prism.obj ./usr/share/mode13/palettes/default.toml \
         ./usr/share/mode13/colour_cube.mtl ./usr/share/mode13/scenes/colours.toml \
         ./usr/include/mode13/mode13.hpp ./usr/include/mode13/version.hpp; do
  grep -qxF "$f" <<<"$contents" || { echo "FAIL: $f is not in the package"; exit 1; }
done
grep -qE '^\./usr/lib/.*cmake/mode13/mode13Config\.cmake$' <<<"$contents" ||
  { echo "FAIL: no mode13Config.cmake"; exit 1; }
grep -qE '^\./usr/lib/.*pkgconfig/mode13\.pc$' <<<"$contents" || { echo "FAIL: no mode13.pc"; exit 1; }

root=$work/root
dpkg -x "$deb" "$root"
cd "$work"
"$root/usr/bin/mode13" --version
"$root/usr/bin/mode13" render --indices "$work/render.raw"
[[ $(stat -c %s "$work/render.raw") == 64000 ]] || { echo "FAIL: render.raw is not 64000 bytes"; exit 1; }
"$root/usr/bin/mode13" render --scene "$root/usr/share/mode13/scenes/colours.toml" --indices "$work/colours.raw"
[[ $(stat -c %s "$work/colours.raw") == 64000 ]] || { echo "FAIL: colours.raw is not 64000 bytes"; exit 1; }
"$root/usr/bin/mode13" bench --quick --scenes l_prism --no-llvmpipe >"$work/bench.txt" 2>"$work/bench.err"
grep -q l_prism "$work/bench.txt" || { echo "FAIL: bench printed no l_prism row"; exit 1; }
echo "package: fields, contents and the unpacked mode13 all good"
