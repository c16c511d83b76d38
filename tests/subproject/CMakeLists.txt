# A parent project that takes mode13 in with add_subdirectory (tests/check_subproject.sh):
# `plain` does not link mode13 and must see none of its flags; `user` links mode13::io.
cmake_minimum_required(VERSION 3.25)
project(mode13_parent LANGUAGES CXX)
add_subdirectory(${MODE13_SOURCE} mode13)
add_executable(plain plain.cpp)
add_executable(user user.cpp)
target_link_libraries(user PRIVATE mode13::io)
