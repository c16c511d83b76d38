#!/usr/bin/env bash
# The core (src/core) includes only the core's own public headers and the standard library:
# no header of another mode13 layer (load, io, platform, reference) and none of a platform
# or file-format library (GL, GLFW, OSMesa, X11, libpng, giflib, toml++). Asks the compiler
# for every header each source file reaches (-M), so an indirect include counts too.
set -euo pipefail
cxx=${1:?usage: check_core_headers.sh CXX SOURCE_DIR GENERATED_INCLUDE_DIR}
src=${2:?}
gen=${3:?}
core_headers=(angle fixed frame int128 mesh pipeline quality raster track vec)
status=0
count=0
for f in "$src"/src/core/*.cpp; do
  deps=$("$cxx" -std=c++20 -I"$src/include" -I"$gen" -M "$f" | tr -s ' \\' '\n' | grep -v ':$' | grep -v '^$')
  while read -r h; do
    count=$((count + 1))
    case $h in
      "$src"/include/mode13/*)
        name=$(basename "$h" .hpp)
        if [[ $h == */platform/* || ! " ${core_headers[*]} " =~ " $name " ]]; then
          echo "$f includes $h: not a core header"; status=1
        fi ;;
      */GL/*|*/GLFW/*|*/X11/*|*png*.h|*gif_lib*|*/toml++/*|*osmesa*)
        echo "$f includes $h: a platform or file-format header"; status=1 ;;
    esac
  done <<<"$deps"
done
((count > 20)) || { echo "no headers found (the compiler's -M gave nothing)"; exit 1; }
((status == 0)) && echo "src/core: $count header references, all core or standard"
exit $status
