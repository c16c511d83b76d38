#!/usr/bin/env bash
# libOSMesa and libGL both export the gl* API, and a binary linking both breaks OSMesa. The
# platform library and the mode13 executable must therefore call no gl* or OSMesa* symbol
# directly (the presenter takes GL through get-proc-address) and link neither library.
set -euo pipefail
lib=${1:?usage: check_gl_apart.sh libmode13_platform.a mode13}
exe=${2:?usage: check_gl_apart.sh libmode13_platform.a mode13}
if hits=$(nm -u "$lib" | grep -E '^\s+U (gl[A-Z]|OSMesa)'); then
  echo "direct GL or OSMesa calls in $lib:"
  echo "$hits"
  exit 1
fi
if hits=$(readelf -d "$exe" | grep -E 'NEEDED.*(libGL|libOSMesa|libglapi|libOpenGL|libGLX)'); then
  echo "$exe links a GL library:"
  echo "$hits"
  exit 1
fi
echo "$lib calls GL only through get-proc-address; $exe links neither libGL nor libOSMesa"
