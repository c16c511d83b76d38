// WebSound (audio_web.hpp): the page's one sound, kept in JavaScript as Module.mode13Sound —
// an AudioContext, the decoded AudioBuffer, and the AudioBufferSourceNode playing it.
// The JavaScript below is joined into one line by the preprocessor: every statement ends in
// a semicolon, and it holds no comment.
#include "audio_web.hpp"

#include <emscripten.h>

#include "mode13/music.hpp"

namespace mode13::web {
namespace {

EM_JS(int, sound_open, (const char* url, double sample, int rate), {
  const Context = globalThis.AudioContext || globalThis.webkitAudioContext;
  if (!Context) return 0;
  let ctx;
  try {
    ctx = new Context({sampleRate : rate});
  } catch (e) {
    ctx = new Context();
  }
  const s = {ctx : ctx, rate : rate, buffer : null, source : null, startedAt : 0, offset : sample,
             failed : "", url : UTF8ToString(url)};
  s.unlock = function() { s.ctx.resume(); };
  document.addEventListener("pointerdown", s.unlock, true);
  document.addEventListener("keydown", s.unlock, true);
  fetch(s.url)
      .then(function(r) {
        if (!r.ok) throw new Error(r.status + " " + r.statusText);
        return r.arrayBuffer();
      })
      .then(function(bytes) { return s.ctx.decodeAudioData(bytes); })
      .then(function(buffer) { s.buffer = buffer; })
      .catch(function(e) { s.failed = s.url + ": " + (e && e.message ? e.message : String(e)); });
  Module.mode13Sound = s;
  return 1;
});

EM_JS(void, sound_close, (), {
  const s = Module.mode13Sound;
  if (s.source) s.source.stop();
  document.removeEventListener("pointerdown", s.unlock, true);
  document.removeEventListener("keydown", s.unlock, true);
  s.ctx.close();
  delete Module.mode13Sound;
});

EM_JS(int, sound_state, (), {
  const s = Module.mode13Sound;
  if (s.failed) return 3;
  if (!s.buffer) return 0;
  return s.ctx.state == "running" ? 2 : 1;
});

EM_JS(int, sound_failed, (char* out, int size), {
  return stringToUTF8(Module.mode13Sound.failed, out, size);
});

EM_JS(double, sound_position, (), {
  const s = Module.mode13Sound;
  if (!s.source) return s.offset;
  return s.offset + Math.max(0, Math.floor((s.ctx.currentTime - s.startedAt) * s.rate));
});

EM_JS(void, sound_start, (), {
  const s = Module.mode13Sound;
  if (s.source || !s.buffer || s.ctx.state != "running") return;
  s.source = s.ctx.createBufferSource();
  s.source.buffer = s.buffer;
  s.source.connect(s.ctx.destination);
  s.startedAt = s.ctx.currentTime;
  s.source.start(0, s.offset / s.rate);
});

EM_JS(void, sound_stop, (), {
  const s = Module.mode13Sound;
  if (!s.source) return;
  s.offset += Math.max(0, Math.floor((s.ctx.currentTime - s.startedAt) * s.rate));
  s.source.stop();
  s.source.disconnect();
  s.source = null;
});

EM_JS(void, sound_seek, (double sample), {
  const s = Module.mode13Sound;
  s.offset = sample;
  s.startedAt = s.ctx.currentTime;
  if (!s.source) return;
  s.source.stop();
  s.source.disconnect();
  s.source = s.ctx.createBufferSource();
  s.source.buffer = s.buffer;
  s.source.connect(s.ctx.destination);
  s.source.start(0, s.offset / s.rate);
});

EM_JS(int, sound_playing, (), { return Module.mode13Sound.source ? 1 : 0; });

}  // namespace

std::unique_ptr<WebSound> WebSound::open(const std::string& module, int64_t sample, std::string& why) {
  // The page's URL of the module's WAV: its path in the page's file system, relative to
  // the page (the demo's assets are embedded at /assets and served at assets/).
  std::string url = module + ".wav";
  while (url.starts_with('/')) url.erase(0, 1);
  if (!sound_open(url.c_str(), static_cast<double>(sample), kMusicRate)) {
    why = "this browser has no Web Audio";
    return nullptr;
  }
  return std::unique_ptr<WebSound>(new WebSound());
}

WebSound::~WebSound() { sound_close(); }

WebSound::State WebSound::state() const { return static_cast<State>(sound_state()); }

std::string WebSound::failed() const {
  char text[512];
  sound_failed(text, sizeof text);
  return text;
}

int64_t WebSound::position() const { return static_cast<int64_t>(sound_position()); }
void WebSound::pause() { sound_stop(); }
void WebSound::resume() { sound_start(); }
bool WebSound::playing() const { return sound_playing() != 0; }
void WebSound::seek(int64_t sample) { sound_seek(static_cast<double>(sample)); }

}  // namespace mode13::web
