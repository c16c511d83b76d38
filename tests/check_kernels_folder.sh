#!/usr/bin/env bash
# Each instruction set lives in src/core/kernels/ (issue 24): no intrinsic, target attribute,
# CPU query, inline assembly or instruction-set #if anywhere else in the core or in the public
# headers, and the public headers say nothing of lanes or instruction sets. Then, given the
# core's object files, that the AVX2 and AVX-512 kernels' objects define no weak symbol: an
# out-of-line copy of an inline function compiled there could be the one the linker keeps
# for every caller, on a processor without those instructions (kernels/lanes.hpp).
set -euo pipefail
src=${1:?usage: check_kernels_folder.sh SOURCE_DIR [OBJECT...]}
shift
status=0
pattern='_mm[0-9]*_|__m(64|128|256|512)|[a-z]*intrin\.h|arm_neon\.h|target\(|target_clones|__builtin_cpu|__(SSE|AVX|ARM_NEON|wasm_simd)[0-9A-Za-z_]*__|__(x86_64|i386|aarch64|arm)__|\basm\b|__asm__'
if hits=$(grep -rnE "$pattern" "$src/src/core" "$src/include" --include='*.hpp' --include='*.cpp' --include='*.h' |
          grep -v "^$src/src/core/kernels/"); then
  echo "instruction-set code outside src/core/kernels/:"
  echo "$hits"
  status=1
fi
if hits=$(grep -rniwE 'lanes?|simd|sse2|avx2?|avx-?512' "$src/include"); then
  echo "the public headers speak of lanes or instruction sets:"
  echo "$hits"
  status=1
fi
checked=0
for object in "$@"; do
  case $object in
    */kernels/avx*) ;;
    *) continue ;;
  esac
  checked=$((checked + 1))
  # (DW.ref.__gxx_personality_v0, the unwinder's pointer to its personality routine, is data.)
  if weak=$(nm -C --defined-only "$object" | grep -E ' [WVw] ' | grep -v ' DW\.ref\.'); then
    echo "$object defines weak symbols (inline functions left out of line):"
    echo "$weak"
    status=1
  fi
done
((status == 0)) && echo "src/core: instruction sets only in src/core/kernels/ ($checked AVX kernel objects without weak symbols)"
exit $status
