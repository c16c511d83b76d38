# Cross-compiling for AArch64 with Debian's cross compiler (g++-aarch64-linux-gnu) and
# multiarch libraries (libpng-dev:arm64, libtomlplusplus-dev:arm64), found in
# /usr/lib/aarch64-linux-gnu; headers are shared in /usr/include. Use with
# -DMODE13_BUILD_PLATFORM=OFF (tools/cross). The binaries run under qemu-aarch64.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)
# pkg-config (toml++) reads the target's .pc files, never the build machine's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
