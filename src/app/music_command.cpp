// `mode13 music MODULE [--out FILE.wav]`: what a demo's music is (title, channels, length,
// the rows a second its first row sets),
// and its samples as a WAV file: 16-bit PCM stereo at kMusicRate, the song once through, as
// Music renders it (music.hpp). The browser page plays a demo's music from such a file,
// since libopenmpt is not in the WebAssembly build (tools/web writes them; docs/demos.md).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "mode13/files.hpp"
#include "mode13/music.hpp"

namespace mode13::app {
namespace {

// The sample frames rendered at a time (Music gives the same samples however they are cut).
constexpr size_t kBlockFrames = 512;

void put_le(std::string& out, uint32_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

// A RIFF WAVE file of `frames` sample frames of the music from its position.
std::string render_wav(Music& music, int64_t frames) {
  constexpr uint32_t kBytesPerFrame = kMusicChannels * sizeof(int16_t);
  const uint32_t data_bytes = static_cast<uint32_t>(frames) * kBytesPerFrame;  // < 4 GiB: kMaxMusicSeconds
  std::string out;
  out.reserve(44 + data_bytes);
  out += "RIFF";
  put_le(out, 36 + data_bytes, 4);
  out += "WAVEfmt ";
  put_le(out, 16, 4);  // the PCM format chunk
  put_le(out, 1, 2);   // PCM
  put_le(out, kMusicChannels, 2);
  put_le(out, kMusicRate, 4);
  put_le(out, kMusicRate * kBytesPerFrame, 4);
  put_le(out, kBytesPerFrame, 2);
  put_le(out, 16, 2);
  out += "data";
  put_le(out, data_bytes, 4);
  std::vector<int16_t> block(kBlockFrames * kMusicChannels);
  for (int64_t done = 0; done < frames; done += static_cast<int64_t>(kBlockFrames)) {
    const size_t n = static_cast<size_t>(std::min<int64_t>(frames - done, kBlockFrames)) * kMusicChannels;
    music.render({block.data(), n});
    for (size_t i = 0; i < n; ++i) put_le(out, static_cast<uint16_t>(block[i]), 2);  // little-endian on any CPU
  }
  return out;
}

}  // namespace

Command add_music_command(CLI::App& app) {
  struct State {
    std::string module, out;
  };
  auto st = std::make_shared<State>();
  CLI::App* c = app.add_subcommand("music", "a demo's music: a tracker module's title and length, or its samples as a WAV");
  c->add_option("MODULE", st->module, "a tracker module (MOD, S3M, XM, IT, ...)")->required()->check(not_empty());
  c->add_option("--out", st->out, "write the song's samples to this WAV file (16-bit stereo, 48 kHz)")
      ->check(not_empty());
  return [st] {
    return run_reporting("music", [&] {
      Music music = Music::load(st->module);
      const int64_t frames = music.length();
      std::string title = music.title().substr(0, 64);  // the module's bytes: no control characters
      std::replace_if(title.begin(), title.end(), [](char ch) { return (ch >= 0 && ch < ' ') || ch == 0x7f; }, '?');
      char length[64];
      std::snprintf(length, sizeof length, "%.3f s", static_cast<double>(frames) / kMusicRate);
      char rows[32];
      std::snprintf(rows, sizeof rows, "%.6g", music.rows_per_second());
      std::cout << st->module << ": \"" << title << "\", " << music.channels() << " channels, " << length << " ("
                << frames << " sample frames at " << kMusicRate << " Hz), " << rows
                << " rows a second at its start\n";
      if (!st->out.empty()) {
        write_file_atomically(st->out, render_wav(music, frames));
        std::cout << "wrote " << st->out << '\n';
      }
      return kExitOk;
    });
  };
}

}  // namespace mode13::app
