#!/usr/bin/env bash
# mode13 as a subproject (add_subdirectory): configures tests/subproject (configure only, no
# build) and checks that mode13 adds no tests, examples, benchmarks or tools, installs
# nothing, sets no build type, and that a parent target not linking mode13 gets none of its
# flags, while one linking mode13::io gets its headers and C++20.
#   check_subproject.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=${1:?usage: check_subproject.sh SOURCE_DIR WORK_DIR}
work=${2:?}
rm -rf "$work"
cmake -S "$src/tests/subproject" -B "$work" -DMODE13_SOURCE="$src" \
      -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
fail() { echo "FAIL: $*"; exit 1; }
targets=$(cmake --build "$work" --target help)
for t in test_core make_assets hello_frame mode13_stages; do
  grep -qw "$t" <<<"$targets" && fail "the subproject built $t"
done
grep -qw mode13_core <<<"$targets" || fail "no mode13_core target"
[[ -z $(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$work/CMakeCache.txt") ]] || fail "CMAKE_BUILD_TYPE was set"
[[ ! -e $work/mode13/CTestTestfile.cmake && ! -e $work/CTestTestfile.cmake ]] || fail "tests were added"
grep -q "file(INSTALL" "$work/mode13/cmake_install.cmake" && fail "the subproject installs files"
commands=$work/compile_commands.json
plain=$(grep '"command"' "$commands" | grep 'plain.cpp')
user=$(grep '"command"' "$commands" | grep 'user.cpp')
[[ $plain != *-W* && $plain != *std=* ]] || fail "plain.cpp gets mode13's flags: $plain"
[[ $user == *"++20"* && $user == *"$src/include"* && $user != *-Wall* ]] ||
  fail "user.cpp: $user"
echo "subproject: no tests, tools, examples, benchmarks, installs, build type or flags leak"
