# The core's kernels (kernels.hpp), each instruction set in its own files compiled with its
# own flags: the portable and SSE2 sets with the core's (mode13_core_sources), the AVX2 and
# AVX-512 sets, on x86-64 with GCC or Clang, with theirs. dispatch.cpp runs the widest the
# processor has. Nothing outside src/core/kernels/ holds an intrinsic, a target attribute or
# an instruction-set #if (tests/check_kernels_folder.sh).
#
# A kernel file must not leave an out-of-line copy of an inline function (its own headers'
# are in unnamed namespaces): the linker keeps one copy of each, perhaps the AVX-512 one,
# which a processor without AVX-512 cannot run. The same test checks the objects for it.
set(MODE13_CORE_INTERNAL_INCLUDE ${PROJECT_SOURCE_DIR}/src/core)
target_include_directories(mode13_core PRIVATE ${MODE13_CORE_INTERNAL_INCLUDE})
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(mode13_core PRIVATE ${mode13_core_avx2_sources} ${mode13_core_avx512_sources})
  set_source_files_properties(${mode13_core_avx2_sources} PROPERTIES COMPILE_OPTIONS "-mavx2")
  # (GCC 12 warns of its AVX-512 headers' own _mm512_undefined_epi32.)
  set_source_files_properties(${mode13_core_avx512_sources} PROPERTIES COMPILE_OPTIONS
    "-mavx2;-mavx512f;-mavx512vl;-mavx512dq;-mavx512cd;-mavx512bw;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
  set_source_files_properties(src/core/kernels/dispatch.cpp PROPERTIES COMPILE_DEFINITIONS MODE13_KERNELS_AVX=1)
endif()
