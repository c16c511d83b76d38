// The sound device through SDL2's audio subsystem (audio.hpp): SDL_InitSubSystem of audio
// alone, a callback that renders the Music into each buffer the device asks for.
//
// Why SDL2 and not OpenAL Soft (measured on Debian 12: SDL 2.26.5, OpenAL Soft 1.19.1; the
// commands are in docs/demos.md, "Music"):
//   - Exact samples. SDL's disk driver (SDL_AUDIODRIVER=disk, SDL_DISKAUDIOFILE=FILE) writes
//     the callback's bytes unchanged: 97280 frames of a known pattern, 0 differ. OpenAL
//     Soft's wave writer (ALSOFT_CONF with drivers = wave) mixes in float: its file was 48
//     frames late and up to 2 off in every sample, even with AL_DIRECT_CHANNELS_SOFT, so no
//     test could compare it with the Music's samples.
//   - The device pulls. SDL calls back for each buffer on its own thread; OpenAL Soft 1.19
//     has no callback buffers, only a queue the program must keep topped up and poll.
//   - Packaged and small. libsdl2-dev is in Debian 12 with the disk and dummy drivers
//     (SDL_GetAudioDriver lists pulseaudio, alsa, sndio, pipewire, dsp, disk, dummy);
//     OpenAL's headers (libopenal-dev) would be one more package.
//   - Latency. SDL gives the buffer asked for (256, 1024 and 4096 frames: 256, 1024, 4096)
//     and opens in 0.2 to 0.4 ms; the disk driver writes at the pace of a device (48637
//     frames a second for 1024-frame buffers, its sleep rounded down to whole ms).
// SDL2 is opened by the first open(), not linked: loading it and the libraries it needs cost
// every run of mode13 some 7 ms at start, sound or none. No libSDL2: open() says so.
// SDL_INIT_AUDIO brings SDL's event subsystem, whose SIGINT and SIGTERM handlers would turn
// Ctrl+C into an SDL_QUIT event nobody polls: SDL_HINT_NO_SIGNAL_HANDLERS keeps them out.
#include <SDL.h>
#include <dlfcn.h>

#include <atomic>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "mode13/platform/audio.hpp"

namespace mode13::platform {
namespace {

// The SDL functions used here, looked up in libSDL2 when the first device opens.
#define MODE13_SDL_CALLS(X)                                                                      \
  X(SDL_CloseAudioDevice) X(SDL_GetCurrentAudioDriver) X(SDL_GetError) X(SDL_InitSubSystem)     \
  X(SDL_LockAudioDevice) X(SDL_OpenAudioDevice) X(SDL_PauseAudioDevice) X(SDL_QuitSubSystem)    \
  X(SDL_SetHint) X(SDL_UnlockAudioDevice)

struct SdlCalls {
#define MODE13_SDL_POINTER(name) decltype(&::name) name = nullptr;
  MODE13_SDL_CALLS(MODE13_SDL_POINTER)
#undef MODE13_SDL_POINTER
};

// The calls, or null with `why` when libSDL2 cannot be opened (looked for once).
const SdlCalls* sdl(std::string* why = nullptr) {
  static const std::pair<SdlCalls, std::string> opened = [] {
    SdlCalls c;
    void* lib = dlopen("libSDL2-2.0.so.0", RTLD_NOW | RTLD_LOCAL);  // kept open, as if linked
    if (lib == nullptr) return std::pair{c, std::string("no SDL2 (") + dlerror() + ")"};
#define MODE13_SDL_LOOK_UP(name)                                                        \
  c.name = reinterpret_cast<decltype(&::name)>(dlsym(lib, #name));                      \
  if (c.name == nullptr) return std::pair{SdlCalls{}, std::string("no " #name " in libSDL2")};
    MODE13_SDL_CALLS(MODE13_SDL_LOOK_UP)
#undef MODE13_SDL_LOOK_UP
    return std::pair{c, std::string()};
  }();
  if (!opened.second.empty()) {
    if (why) *why = opened.second;
    return nullptr;
  }
  return &opened.first;
}

// libasound (which SDL's alsa driver loads) prints its errors to stderr itself, nine lines
// of them on a machine without a sound card; this handler keeps them out of the demo's.
void alsa_silent(const char*, int, const char*, int, const char*, ...) {}

void silence_alsa() {
  void* alsa = dlopen("libasound.so.2", RTLD_LAZY | RTLD_NOLOAD);  // only if SDL loaded it
  if (!alsa) return;
  using Handler = void (*)(const char*, int, const char*, int, const char*, ...);
  if (auto set = reinterpret_cast<int (*)(Handler)>(dlsym(alsa, "snd_lib_error_set_handler"))) set(alsa_silent);
  dlclose(alsa);  // SDL's reference keeps it loaded
}

}  // namespace

// From here on every SDL call goes through the table (open() has opened it).
#define SDL_CloseAudioDevice (sdl()->SDL_CloseAudioDevice)
#define SDL_GetCurrentAudioDriver (sdl()->SDL_GetCurrentAudioDriver)
#define SDL_GetError (sdl()->SDL_GetError)
#define SDL_InitSubSystem (sdl()->SDL_InitSubSystem)
#define SDL_LockAudioDevice (sdl()->SDL_LockAudioDevice)
#define SDL_OpenAudioDevice (sdl()->SDL_OpenAudioDevice)
#define SDL_PauseAudioDevice (sdl()->SDL_PauseAudioDevice)
#define SDL_QuitSubSystem (sdl()->SDL_QuitSubSystem)
#define SDL_SetHint (sdl()->SDL_SetHint)
#define SDL_UnlockAudioDevice (sdl()->SDL_UnlockAudioDevice)

struct AudioOut::Impl {
  explicit Impl(Music m) : music(std::move(m)), clock(music.position()) {}
  Music music;                  // the device thread's while it is open
  std::atomic<int64_t> clock;   // position(): the first sample frame of the last buffer
  SDL_AudioDeviceID device = 0;
  int buffer = 0;

  // SDL's callback, on its audio thread, with the device's lock held.
  static void SDLCALL fill(void* self, Uint8* stream, int bytes) {
    Impl& a = *static_cast<Impl*>(self);
    a.clock.store(a.music.position(), std::memory_order_release);
    try {
      a.music.render({reinterpret_cast<int16_t*>(stream), static_cast<size_t>(bytes) / sizeof(int16_t)});
    } catch (...) {  // nothing may leave a C callback: a buffer that fails plays silent
      std::memset(stream, 0, static_cast<size_t>(bytes));
    }
  }
};

std::unique_ptr<AudioOut> AudioOut::open(Music music, std::string& why, int buffer_frames) {
  if (buffer_frames < 64 || buffer_frames > 16384 || !std::has_single_bit(static_cast<unsigned>(buffer_frames)))
    throw std::invalid_argument("AudioOut::open: buffer_frames must be a power of two in 64..16384, not " +
                                std::to_string(buffer_frames));
  if (sdl(&why) == nullptr) return nullptr;
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  if (SDL_InitSubSystem(SDL_INIT_AUDIO) != 0) {
    why = SDL_GetError();
    return nullptr;
  }
  if (const char* driver = SDL_GetCurrentAudioDriver(); driver && std::strcmp(driver, "alsa") == 0) silence_alsa();
  auto impl = std::make_unique<Impl>(std::move(music));
  SDL_AudioSpec want{}, have{};
  want.freq = kMusicRate;
  want.format = AUDIO_S16SYS;
  want.channels = kMusicChannels;
  want.samples = static_cast<Uint16>(buffer_frames);
  want.callback = Impl::fill;
  want.userdata = impl.get();
  // No changes allowed: SDL converts when the device differs, so the callback's buffers are
  // always the Music's format.
  impl->device = SDL_OpenAudioDevice(nullptr, 0, &want, &have, 0);
  if (impl->device == 0) {
    why = SDL_GetError();
    SDL_QuitSubSystem(SDL_INIT_AUDIO);
    return nullptr;
  }
  impl->buffer = have.samples;
  return std::unique_ptr<AudioOut>(new AudioOut(std::move(impl)));
}

AudioOut::AudioOut(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

AudioOut::~AudioOut() {
  SDL_CloseAudioDevice(impl_->device);  // stops the thread: the Music is this thread's again
  SDL_QuitSubSystem(SDL_INIT_AUDIO);
}

int64_t AudioOut::position() const { return impl_->clock.load(std::memory_order_acquire); }

void AudioOut::pause() {
  SDL_PauseAudioDevice(impl_->device, 1);
  playing_ = false;
}

void AudioOut::resume() {
  SDL_PauseAudioDevice(impl_->device, 0);
  playing_ = true;
}

void AudioOut::seek(int64_t sample) {
  if (sample < 0) throw std::invalid_argument("AudioOut::seek: a sample frame >= 0, not " + std::to_string(sample));
  struct Lock {  // the device's lock: no callback runs while the Music moves
    SDL_AudioDeviceID device;
    explicit Lock(SDL_AudioDeviceID d) : device(d) { SDL_LockAudioDevice(device); }
    ~Lock() { SDL_UnlockAudioDevice(device); }
  } lock(impl_->device);
  impl_->music.seek(sample);
  impl_->clock.store(impl_->music.position(), std::memory_order_release);
}

int AudioOut::buffer_frames() const { return impl_->buffer; }

std::string AudioOut::driver() const {
  const char* name = SDL_GetCurrentAudioDriver();
  return name ? name : "";
}

}  // namespace mode13::platform
