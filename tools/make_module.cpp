// make_module — writes mode13's example music, a 4-channel ProTracker module:
//   make_module OUT.mod        (the committed one: make_module assets/music/intro.mod)
// The tune of the example demo (assets/demos/intro.toml): 160 rows at 8 rows a second, 20 s,
// in ten bars of 16 rows and the demo's three parts — bars 0-2 (rows 0-47) an open fifth
// fading in with the cube, then a beat and a bass; bars 3-7 (rows 48-127) the whole band and
// a melody in A minor under the torus and the sphere; bars 8-9 (rows 128-159) the finale,
// thinner, resolving on A minor and fading out with the picture. Every sample is made here in
// integers (the sine is mode13's own table, the noise a fixed-seed LCG), so the file is the
// same bytes on every machine, and a test holds the committed file to this program's output:
// rerun it rather than editing the module.
//
// CONVENTIONS
//   Format   ProTracker "M.K.": a 20-byte title, 31 sample headers (lengths and loops in
//            16-bit words, big-endian), the song's positions, then patterns of 64 rows of 4
//            cells (sample, period, effect), then the samples, 8-bit signed. Each bar is one
//            pattern played to its row 15, where a pattern break (D00) ends it, so position N
//            is bar N and demo row 16 N + r.
//   Time     speed 6 (ticks a row) at 120 BPM (a tick is 2.5 / 120 s): 8 rows a second, set
//            by F06 and F78 on row 0.
//   Pitch    a sample played at period p runs at kPaulaClock / p bytes a second (PAL). A
//            looped cycle of N bytes sounds at kPaulaClock / (p N) Hz: the 64-byte cycles of
//            the bass and the chords sound C-2 at 129.5 Hz (C3, 18 cents flat), the 32-byte lead
//            cycle an octave higher; all are tuned alike, so they agree with each other. The
//            drums are made for C-3 (kDrumRate bytes a second).
//   Noise    x <- 1664525 x + 1013904223 (mod 2^32), its top 8 bits as a signed byte.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mode13/angle.hpp"
#include "mode13/files.hpp"

namespace {

constexpr int kPaulaClock = 3546895;          // PAL Amiga: bytes a second = clock / period
constexpr int kDrumPeriod = 214;              // C-3
constexpr int kDrumRate = kPaulaClock / kDrumPeriod;  // 16574
constexpr int kChannels = 4;
constexpr int kRows = 64;                     // rows stored in a pattern
constexpr int kBarRows = 16;                  // rows played of each (a D00 on row 15)

// ProTracker's periods at finetune 0, octaves 1-3, C to B.
constexpr std::array<std::array<int, 12>, 3> kPeriods{{
    {856, 808, 762, 720, 678, 640, 604, 570, 538, 508, 480, 453},
    {428, 404, 381, 360, 339, 320, 302, 285, 269, 254, 240, 226},
    {214, 202, 190, 180, 170, 160, 151, 143, 135, 127, 120, 113},
}};

// ---- Synthesis: integers only ----

struct Sample {
  std::string name;
  int volume = 64;            // 0..64
  std::vector<int8_t> data;   // even length; a one-shot's first two bytes 0 (ProTracker
                              // plays that word over and over once the sample has ended)
  size_t loop_start = 0;      // bytes
  size_t loop_length = 0;     // bytes; 0: played once
};

// a / b rounded to nearest, halves away from zero (b > 0).
int64_t div_round(int64_t a, int64_t b) { return a >= 0 ? (a + b / 2) / b : -((-a + b / 2) / b); }

int8_t clamp_byte(int64_t v) { return static_cast<int8_t>(v < -127 ? -127 : v > 127 ? 127 : v); }

// amplitude * sin(phase) for a binary angle (2^32 a turn), rounded.
int64_t sine(uint32_t phase, int64_t amplitude) {
  return mode13::shift_round(int64_t{mode13::sin_fine(mode13::Angle{phase})} * amplitude,
                             mode13::kSineFineBits);
}

// The phase step of `millihertz` at `rate` bytes a second.
uint32_t phase_step(int64_t millihertz, int rate) {
  return static_cast<uint32_t>((millihertz << 32) / (int64_t{1000} * rate));
}

// An exponential decay in Q16: value * (1 - 1/time_constant) each step.
struct Decay {
  int64_t value = 65536;
  int64_t time_constant;  // in steps
  int64_t step() {
    const int64_t v = value;
    value -= div_round(value, time_constant);
    return v;
  }
};

struct Noise {
  uint32_t state;
  int next() {
    state = state * 1664525u + 1013904223u;
    return static_cast<int>(state >> 24) - 128;
  }
};

// The last `n` bytes brought linearly to 0, so that a one-shot ends without a click.
void fade_tail(std::vector<int8_t>& data, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    int8_t& b = data[data.size() - 1 - i];
    b = static_cast<int8_t>(div_round(int64_t{b} * static_cast<int64_t>(i),
                                      static_cast<int64_t>(n)));
  }
}

// A kick: a sine falling from 180 Hz to 45 Hz (time constant 30 ms) under a decay of 55 ms.
Sample kick() {
  Sample s{"kick", 64, std::vector<int8_t>(4800)};
  Decay pitch{65536, kDrumRate * 30 / 1000}, level{65536, kDrumRate * 55 / 1000};
  uint32_t phase = 0;
  for (size_t i = 2; i < s.data.size(); ++i) {
    const int64_t millihertz = 45'000 + 135'000 * pitch.step() / 65536;
    // Over full scale at first, clipped: a harder edge.
    s.data[i] = clamp_byte(sine(phase, 160 * level.step()) / 65536);
    phase += phase_step(millihertz, kDrumRate);
  }
  fade_tail(s.data, 400);
  return s;
}

// A snare: a 185 Hz body (time constant 25 ms) under noise (time constant 60 ms).
Sample snare() {
  Sample s{"snare", 52, std::vector<int8_t>(3400)};
  Decay body{65536, kDrumRate * 25 / 1000}, rattle{65536, kDrumRate * 60 / 1000};
  Noise noise{27};
  uint32_t phase = 0;
  for (size_t i = 2; i < s.data.size(); ++i) {
    const int64_t tone = sine(phase, 70 * body.step());
    s.data[i] = clamp_byte((tone + 96 * noise.next() / 128 * rattle.step()) / 65536);
    phase += phase_step(185'000, kDrumRate);
  }
  fade_tail(s.data, 300);
  return s;
}

// A closed hi-hat: noise differenced (its low frequencies taken out), time constant 12 ms.
Sample hat() {
  Sample s{"hat", 30, std::vector<int8_t>(1200)};
  Decay level{65536, kDrumRate * 12 / 1000};
  Noise noise{1013};
  int previous = noise.next();
  for (size_t i = 2; i < s.data.size(); ++i) {
    const int n = noise.next();
    s.data[i] = clamp_byte((n - previous) * level.step() / 65536);
    previous = n;
  }
  fade_tail(s.data, 100);
  return s;
}

// One cycle of `length` bytes (a power of two): the sum of the harmonics h = 1..amps.size()
// at amplitudes amps[h - 1], sine phase, unscaled.
std::vector<int64_t> harmonics(int length, const std::vector<int64_t>& amps) {
  std::vector<int64_t> cycle(length);
  for (int i = 0; i < length; ++i) {
    for (size_t h = 1; h <= amps.size(); ++h) {
      const uint32_t phase = static_cast<uint32_t>((uint64_t{h} * i << 32) / length);
      cycle[i] += sine(phase, amps[h - 1]);
    }
  }
  return cycle;
}

int64_t peak(const std::vector<int64_t>& cycle) {
  int64_t p = 1;
  for (int64_t v : cycle) p = std::max(p, v < 0 ? -v : v);
  return p;
}

// Cycles scaled so that `full` becomes 127, appended to `s`.
void append(Sample& s, const std::vector<int64_t>& cycle, int64_t full) {
  for (int64_t v : cycle) s.data.push_back(clamp_byte(div_round(v * 127, full)));
}

// A looped instrument of one cycle.
Sample looped_cycle(std::string name, int volume, int length, const std::vector<int64_t>& amps) {
  Sample s{std::move(name), volume, {}};
  const std::vector<int64_t> cycle = harmonics(length, amps);
  append(s, cycle, peak(cycle));
  s.loop_length = s.data.size();
  return s;
}

// The bass: a plucked saw. Sixteen 64-byte cycles whose harmonics fall off faster and
// faster (harmonic h at b^(h-1) / h, b from 0.9 to 0.5), the last one looped.
Sample bass() {
  constexpr int kCycle = 64, kCycles = 16, kTop = 31;  // harmonics below the cycle's Nyquist
  Sample s{"bass", 40, {}};
  int64_t full = 0;
  for (int c = 0; c < kCycles; ++c) {
    const int64_t b = 58982 - (58982 - 32768) * c / (kCycles - 1);  // Q16
    std::vector<int64_t> amps(kTop);
    int64_t rolloff = 65536;
    for (int h = 1; h <= kTop; ++h) {
      amps[h - 1] = (int64_t{1} << 24) / h * rolloff / 65536;
      rolloff = rolloff * b / 65536;
    }
    const std::vector<int64_t> cycle = harmonics(kCycle, amps);
    if (c == 0) full = peak(cycle);  // the brightest cycle sets the scale
    append(s, cycle, full);
  }
  s.loop_start = s.data.size() - kCycle;
  s.loop_length = kCycle;
  return s;
}

// The chords: a soft square (odd harmonics to the 9th at 1/h), 64 bytes.
Sample chord() {
  std::vector<int64_t> amps(9);
  for (int h = 1; h <= 9; h += 2) amps[h - 1] = (int64_t{1} << 24) / h;
  return looped_cycle("chord", 28, 64, amps);
}

// The lead: a pulse of a quarter duty (harmonic h at |sin(pi h / 4)| / h, to the 15th), 32 bytes.
Sample lead() {
  std::vector<int64_t> amps(15);
  for (int h = 1; h <= 15; ++h) {
    const int64_t s = sine(static_cast<uint32_t>(h) << 29, int64_t{1} << 24);  // sin(pi h / 4)
    amps[h - 1] = (s < 0 ? -s : s) / h;
  }
  return looped_cycle("lead", 36, 32, amps);
}

// ---- The score ----

enum SampleNumber { kKick = 1, kSnare, kHat, kBass, kChord, kLead };
enum Channel { kDrums, kBassLine, kChords, kMelody };  // panned left, right, right, left

struct Cell {
  int sample = 0, period = 0, effect = 0, param = 0;
};
using Pattern = std::array<std::array<Cell, kChannels>, kRows>;

// A bar of 16 rows. Drums: one character a row, K kick, S snare, H hat, lower case at half
// volume, '.' nothing. The other channels: 16 tokens, each
//   "A-2", "C#3"   a note (octaves 1-3) of the channel's sample;
//   "---"          no new note: the channel's running effect goes on (below);
//   "^^^"          silence (volume 0);
// any of them followed by an effect in three hex digits ("A-2C20": the note at volume 32,
// "---EB3": volume down 3 this row). A held row repeats the running effect: the last
// arpeggio (0xy), vibrato (4xy) or volume slide (Axy, EAx, EBx) since the channel's note.
struct Bar {
  const char* drums;
  const char* bass;
  const char* chords;
  const char* melody;
};

// Chords: Am | F | G || Am | F | C | G | F || G E | Am.
constexpr std::array<Bar, 10> kScore{{
    // Part 1, the cube: the fifth A-E fades in; then a kick and the bass; then the beat.
    {"................",
     "A-1C00 ---EA3 --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---",
     "E-2C00 ---EA2 --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---",
     "--- --- --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---"},
    {"K...K...K...K...",
     "F-1 --- --- ---  --- --- --- ---  F-1 --- --- ---  F-2 --- F-1 ---",
     "F-2047 --- --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---",
     "--- --- --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---"},
    {"K.H.S.H.K.H.sSSS",
     "G-1 --- G-2 ---  G-1 --- G-2 ---  G-1 --- G-2 ---  G-1 G-1 G-2 G-2",
     "G-2047 --- --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---",
     "--- --- --- ---  --- --- --- ---  --- --- --- ---  E-2 --- G-2 ---"},
    // Part 2, the pair: the melody over the whole band, a fill before each change of four.
    {"K.H.S.H.K.HKS.H.",
     "A-1 --- A-2 ---  A-1 --- A-2 ---  A-1 --- A-2 ---  A-1 --- A-2 ---",
     "A-2037 --- --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---",
     "A-2 --- --- C-3  --- --- E-3442 ---  --- --- --- ---  D-3 --- C-3 ---"},
    {"K.H.S.H.K.HKS.H.",
     "F-1 --- F-2 ---  F-1 --- F-2 ---  F-1 --- F-2 ---  F-1 --- F-2 ---",
     "F-2047 --- --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---",
     "C-3 --- --- A-2  --- --- F-2442 ---  --- --- --- ---  A-2 --- C-3 ---"},
    {"K.H.S.H.K.HKS.H.",
     "C-1 --- C-2 ---  C-1 --- C-2 ---  C-1 --- C-2 ---  C-1 --- C-2 ---",
     "C-3047 --- --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---",
     "E-3 --- --- D-3  --- --- C-3442 ---  --- --- --- ---  G-2 --- C-3 ---"},
    {"K.H.S.H.K.HKS.SS",
     "G-1 --- G-2 ---  G-1 --- G-2 ---  G-1 --- G-2 ---  G-1 --- G-2 ---",
     "G-2047 --- --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---",
     "D-3 --- --- B-2  --- --- G-2442 ---  --- --- --- ---  B-2 --- D-3 ---"},
    {"K.H.S.H.K.HKSSSS",
     "F-1 --- F-2 ---  F-1 --- F-2 ---  F-1 --- F-2 ---  F-1 F-2 F-1 F-2",
     "F-2047 --- --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---",
     "A-3 --- --- G-3  --- --- F-3 ---  --- --- E-3 ---  C-3 --- D-3 ---"},
    // Part 3, the finale: the beat thins out, the dominant E, and A minor fading to nothing.
    {"K.......k.......",
     "G-1C20 --- --- ---  --- --- --- ---  E-1C20 --- --- ---  --- --- --- ---",
     "G-2047 --- --- ---  --- --- --- ---  E-2047 --- --- ---  --- --- --- ---",
     "D-3C1C --- --- ---  ---442 --- --- ---  B-2C1C --- --- ---  G#2C1C --- --- ---"},
    {"K...............",
     "A-1C2D ---EB3 --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---",
     "C-3C1E ---EB2 --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---",
     "A-2C1E ---EB2 --- ---  --- --- --- ---  --- --- --- ---  --- --- --- ---"},
}};

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  throw std::runtime_error(std::string("not a hex digit: ") + c);
}

// The period of a note such as "C#3".
int period_of(std::string_view note) {
  static constexpr std::string_view kNames = "C-C#D-D#E-F-F#G-G#A-A#B-";
  const size_t at = kNames.find(note.substr(0, 2));
  const int octave = note[2] - '0';
  if (at == std::string_view::npos || at % 2 != 0 || octave < 1 || octave > 3) {
    throw std::runtime_error("not a note of octaves 1-3: " + std::string(note));
  }
  return kPeriods[octave - 1][at / 2];
}

bool is_running(const Cell& c) {
  return (c.effect == 0x0 && c.param != 0) || c.effect == 0x4 || c.effect == 0xA ||
         (c.effect == 0xE && (c.param >> 4 == 0xA || c.param >> 4 == 0xB));
}

// One channel's line of a bar into `pattern`; `running` is that channel's running effect.
void put_line(Pattern& pattern, int channel, int sample, std::string_view line, Cell& running) {
  int row = 0;
  size_t at = 0;
  while (true) {
    at = line.find_first_not_of(' ', at);
    if (at == std::string_view::npos) break;
    const size_t end = std::min(line.find(' ', at), line.size());
    const std::string_view token = line.substr(at, end - at);
    at = end;
    if ((token.size() != 3 && token.size() != 6) || row == kBarRows) {
      throw std::runtime_error("bad line: " + std::string(line));
    }
    Cell& cell = pattern[row++][channel];
    const std::string_view note = token.substr(0, 3);
    if (note == "^^^") {
      cell.effect = 0xC;
      running = {};
    } else if (note != "---") {
      cell.sample = sample;
      cell.period = period_of(note);
      running = {};
    }
    if (token.size() == 6) {
      cell.effect = hex_digit(token[3]);
      cell.param = hex_digit(token[4]) * 16 + hex_digit(token[5]);
      if (is_running(cell)) running = cell;
    } else if (note == "---") {
      cell.effect = running.effect;
      cell.param = running.param;
    }
  }
  if (row != kBarRows) {
    throw std::runtime_error("a line of " + std::to_string(row) + " rows: " + std::string(line));
  }
}

void put_drums(Pattern& pattern, std::string_view steps, const std::array<Sample, 6>& samples) {
  if (steps.size() != kBarRows) throw std::runtime_error("bad drums: " + std::string(steps));
  for (int row = 0; row < kBarRows; ++row) {
    const char step = steps[row];
    if (step == '.') continue;
    Cell& cell = pattern[row][kDrums];
    switch (step | 0x20) {  // lower case
      case 'k': cell.sample = kKick; break;
      case 's': cell.sample = kSnare; break;
      case 'h': cell.sample = kHat; break;
      default: throw std::runtime_error("bad drum step: " + std::string(steps));
    }
    cell.period = kDrumPeriod;
    if (step >= 'a') {
      cell.effect = 0xC;
      cell.param = samples[cell.sample - 1].volume / 2;
    }
  }
}

// Sets an effect where the score left the cell's effect free.
void put_effect(Cell& cell, int effect, int param) {
  if (cell.effect != 0 || cell.param != 0) {
    throw std::runtime_error("an effect where the score has one");
  }
  cell.effect = effect;
  cell.param = param;
}

std::vector<Pattern> compose(const std::array<Sample, 6>& samples) {
  std::vector<Pattern> patterns(kScore.size());
  std::array<Cell, kChannels> running{};
  for (size_t bar = 0; bar < kScore.size(); ++bar) {
    Pattern& p = patterns[bar];
    put_drums(p, kScore[bar].drums, samples);
    put_line(p, kBassLine, kBass, kScore[bar].bass, running[kBassLine]);
    put_line(p, kChords, kChord, kScore[bar].chords, running[kChords]);
    put_line(p, kMelody, kLead, kScore[bar].melody, running[kMelody]);
    put_effect(p[kBarRows - 1][kDrums], 0xD, 0x00);  // the bar ends at its row 15
  }
  put_effect(patterns[0][0][kDrums], 0xF, 6);       // speed 6
  put_effect(patterns[0][0][kMelody], 0xF, 120);    // 120 BPM
  return patterns;
}

// ---- The file ----

void put_text(std::string& out, std::string_view text, size_t size) {
  if (text.size() > size) throw std::runtime_error("a name too long: " + std::string(text));
  out += text;
  out.append(size - text.size(), '\0');
}

void put_word(std::string& out, size_t v) {
  if (v > 0xFFFF) throw std::runtime_error("a word out of range");
  out += static_cast<char>(v >> 8);
  out += static_cast<char>(v & 0xFF);
}

std::string module_bytes(std::string_view title, const std::array<Sample, 6>& samples,
                         const std::vector<Pattern>& patterns) {
  std::string out;
  put_text(out, title, 20);
  for (size_t i = 0; i < 31; ++i) {
    if (i >= samples.size()) {
      put_text(out, "", 22);  // an empty slot: length 0, finetune 0, volume 0, no loop
      put_word(out, 0);
      put_word(out, 0);
      put_word(out, 0);
      put_word(out, 1);
      continue;
    }
    const Sample& s = samples[i];
    if (s.data.size() % 2 != 0 || s.loop_start % 2 != 0 || s.loop_length % 2 != 0) {
      throw std::runtime_error(s.name + ": an odd length");
    }
    put_text(out, s.name, 22);
    put_word(out, s.data.size() / 2);
    out += '\0';  // finetune 0
    out += static_cast<char>(s.volume);
    put_word(out, s.loop_start / 2);
    put_word(out, s.loop_length ? s.loop_length / 2 : 1);
  }
  out += static_cast<char>(patterns.size());  // song positions: pattern N at position N
  out += static_cast<char>(127);              // restart byte, as ProTracker writes it
  for (size_t i = 0; i < 128; ++i) out += static_cast<char>(i < patterns.size() ? i : 0);
  out += "M.K.";
  for (const Pattern& p : patterns) {
    for (const auto& row : p) {
      for (const Cell& c : row) {
        out += static_cast<char>((c.sample & 0xF0) | (c.period >> 8));
        out += static_cast<char>(c.period & 0xFF);
        out += static_cast<char>(((c.sample & 0x0F) << 4) | c.effect);
        out += static_cast<char>(c.param);
      }
    }
  }
  for (const Sample& s : samples) {
    out.append(reinterpret_cast<const char*>(s.data.data()), s.data.size());
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_module OUT.mod\n");
    return 2;
  }
  try {
    const std::array<Sample, 6> samples{kick(), snare(), hat(), bass(), chord(), lead()};
    const std::string bytes = module_bytes("mode13 intro", samples, compose(samples));
    mode13::write_file_atomically(argv[1], bytes);
    std::printf("wrote %s (%zu bytes)\n", argv[1], bytes.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_module: %s\n", e.what());
    return 1;
  }
  return 0;
}
