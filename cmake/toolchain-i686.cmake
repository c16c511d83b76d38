# Cross-compiling for i686 (32-bit x86: `long` and pointers are 32 bits; no SSE2 by
# Debian's default, so the span loop's plain copy runs; the loader alone is built with SSE2
# doubles, CMakeLists.txt) with Debian's cross compiler (g++-i686-linux-gnu) and multiarch
# libraries (libpng-dev:i386, libtomlplusplus-dev:i386), found in /usr/lib/i386-linux-gnu.
# Use with -DMODE13_BUILD_PLATFORM=OFF (tools/cross). The binaries run under qemu-i386.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR i686)
set(CMAKE_C_COMPILER i686-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER i686-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE i386-linux-gnu)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-i386 -L /usr/i686-linux-gnu)
# pkg-config (toml++) reads the target's .pc files, never the build machine's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/i386-linux-gnu/pkgconfig:/usr/share/pkgconfig)
