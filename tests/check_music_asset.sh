#!/usr/bin/env bash
# The committed example music is tools/make_module's output, byte for byte (issue 27): the
# generator runs into a scratch folder and its file is compared with assets/music/intro.mod.
# A difference means the generator changed without the module being regenerated (or the
# other way round): `make_module assets/music/intro.mod` and commit both.
set -euo pipefail
make_module=${1:?usage: check_music_asset.sh MAKE_MODULE COMMITTED.mod}
committed=${2:?usage: check_music_asset.sh MAKE_MODULE COMMITTED.mod}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$make_module" "$work/intro.mod"
if ! cmp "$work/intro.mod" "$committed"; then
  echo "$committed is not what $make_module writes: regenerate it"
  exit 1
fi
echo "$committed: $(wc -c <"$committed") bytes, as $make_module writes them"
