# An outside project built against an installed mode13 (tests/consumer/run.sh): only
# find_package and the exported targets, nothing of mode13's build tree.
cmake_minimum_required(VERSION 3.25)
project(mode13_consumer LANGUAGES CXX)

find_package(mode13 0.1 REQUIRED)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE mode13::core mode13::load mode13::io mode13::platform)
