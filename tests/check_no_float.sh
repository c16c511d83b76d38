#!/usr/bin/env bash
# Disassembles the per-frame pipeline library and fails on any x87, SSE or AVX
# floating-point instruction: the pipeline is integer-only (docs/design.md).
set -euo pipefail
lib=${1:?usage: check_no_float.sh libmode13_core.a}
listing=$(objdump -d --no-show-raw-insn "$lib")
[[ $(grep -c '^[[:space:]]*[0-9a-f]\+:' <<<"$listing") -gt 100 ]] || { echo "no code found in $lib"; exit 1; }
# Mnemonics only (the field after an address's colon): a hex address such as fadd in a jump's
# target is no instruction.
pattern='^\s*[0-9a-f]+:\s+(v?(add|sub|mul|div|sqrt|min|max|cmp|round)[sp][sd]|v?u?comis[sd]|v?cvt\w*(ss|sd|ps|pd)\w*|f(ld|st|add|mul|div|sub|sqrt|ild|istp)\w*)(\s|$)'
if hits=$(grep -iE "$pattern" <<<"$listing"); then
  echo "floating-point instructions in $lib:"
  head -n 20 <<<"$hits"
  exit 1
fi
echo "$lib: $(grep -c '^[[:space:]]*[0-9a-f]\+:' <<<"$listing") instructions, none floating-point"
