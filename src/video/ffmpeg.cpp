// ffmpeg.cpp — ffmpeg's libraries opened at the first video (ffmpeg.hpp).
#define MODE13_FFMPEG_IMPLEMENTATION
#include "ffmpeg.hpp"

#include <dlfcn.h>

#include <mutex>
#include <string>

#include "mode13/files.hpp"

namespace mode13::ffmpeg {
namespace {

#define MODE13_TEXT(x) #x
#define MODE13_SONAME(library, major) "lib" #library ".so." MODE13_TEXT(major)
// The shared libraries of the major versions whose headers video.cpp was compiled with.
constexpr const char* kAvformat = MODE13_SONAME(avformat, LIBAVFORMAT_VERSION_MAJOR);
constexpr const char* kAvcodec = MODE13_SONAME(avcodec, LIBAVCODEC_VERSION_MAJOR);
constexpr const char* kAvutil = MODE13_SONAME(avutil, LIBAVUTIL_VERSION_MAJOR);
constexpr const char* kSwscale = MODE13_SONAME(swscale, LIBSWSCALE_VERSION_MAJOR);

void* open_library(const char* soname) {
  // Kept open for the life of the program, as a linked library would be.
  void* handle = ::dlopen(soname, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr)
    throw IoError(std::string("video needs ffmpeg's ") + soname + " (Debian's package of that name): " + ::dlerror());
  return handle;
}

Calls open_calls() {
  void* const avformat = open_library(kAvformat);
  void* const avcodec = open_library(kAvcodec);
  void* const avutil = open_library(kAvutil);
  void* const swscale = open_library(kSwscale);
  Calls c;
#define MODE13_FFMPEG_LOOK_UP(library, name)                                                  \
  c.name = reinterpret_cast<decltype(&::name)>(::dlsym(library, #name));                      \
  if (c.name == nullptr) throw IoError(std::string(#name) + " is not in ffmpeg's lib" #library);
  MODE13_FFMPEG_CALLS(MODE13_FFMPEG_LOOK_UP)
#undef MODE13_FFMPEG_LOOK_UP
  return c;
}

}  // namespace

const Calls& calls() {
  static std::once_flag once;
  static Calls c;
  std::call_once(once, [] { c = open_calls(); });  // a throw leaves it to the next call
  return c;
}

}  // namespace mode13::ffmpeg
