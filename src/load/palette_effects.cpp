#include "mode13/palette_effects.hpp"

#include <stdexcept>

#include "mode13/frame.hpp"

namespace mode13 {
namespace {

void check_weight(int weight) {
  if (weight < 0 || weight > kBlendOne)
    throw std::invalid_argument("palette weight " + std::to_string(weight) + " is outside 0..256");
}

uint8_t mix(uint8_t a, uint8_t b, int weight) {
  return static_cast<uint8_t>((a * (kBlendOne - weight) + b * weight + kBlendOne / 2) / kBlendOne);
}

Rgb mix(Rgb a, Rgb b, int weight) {
  return {mix(a.r, b.r, weight), mix(a.g, b.g, weight), mix(a.b, b.b, weight)};
}

}  // namespace

Palette blend_palettes(const Palette& a, const Palette& b, int weight) {
  check_weight(weight);
  Palette out = a;
  for (size_t i = 0; i < out.colors.size(); ++i) out.colors[i] = mix(a.colors[i], b.colors[i], weight);
  return out;
}

Palette fade_palette(const Palette& palette, Rgb to, int weight) {
  check_weight(weight);
  Palette out = palette;
  for (Rgb& c : out.colors) c = mix(c, to, weight);
  return out;
}

Palette cycle_ramp(const Palette& palette, int ramp, int steps, int first) {
  if (ramp < 0 || ramp >= kRamps)
    throw std::invalid_argument("ramp " + std::to_string(ramp) + " is outside 0..15");
  if (first < 0 || first > kMaxShade)
    throw std::invalid_argument("first shade " + std::to_string(first) + " is outside 0..15");
  Palette out = palette;
  const int n = kShadesPerRamp - first;
  const int shift = ((steps % n) + n) % n;
  for (int s = first; s < kShadesPerRamp; ++s) {
    const int from = first + ((s - first - shift) % n + n) % n;
    out.colors[palette_index(ramp, s)] = palette.colors[palette_index(ramp, from)];
  }
  return out;
}

}  // namespace mode13
