# Sanitizer and fuzzer builds (issue 6). Included by the top-level CMakeLists.txt.
#   MODE13_SANITIZE=ON  every target built with AddressSanitizer + UndefinedBehaviorSanitizer,
#                       any report fatal (tools/sanitize: build-asan, Debug at -O1 so that
#                       the asserts are on too).
#   MODE13_FUZZ=ON      the same sanitizers, plus the libFuzzer targets in fuzz/ (clang only;
#                       tools/fuzz: build-fuzz).
option(MODE13_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MODE13_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)

if(MODE13_SANITIZE OR MODE13_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MODE13_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MODE13_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
