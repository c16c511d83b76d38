// Error of a frame against the reference (error_metrics.hpp).
#include "mode13/error_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace mode13 {

ShadeImage shade_image(const Frame& frame) {
  ShadeImage out;
  out.shade.resize(kFramePixels);
  out.covered.resize(kFramePixels);
  out.ramp.resize(kFramePixels);
  for (int i = 0; i < kFramePixels; ++i) {
    out.covered[i] = frame.pixels[i] != 0 ? 1 : 0;
    out.shade[i] = out.covered[i] ? frame.pixels[i] & kMaxShade : 0;
    out.ramp[i] = static_cast<uint8_t>(frame.pixels[i] / kShadesPerRamp);
  }
  return out;
}

ErrorStats error_stats(std::vector<double> samples) {
  ErrorStats out;
  out.count = static_cast<int>(samples.size());
  if (samples.empty()) return out;
  double sum = 0;
  for (double e : samples) sum += e;
  out.mean = sum / samples.size();
  std::sort(samples.begin(), samples.end());
  out.max = samples.back();
  const size_t rank = static_cast<size_t>(std::ceil(0.99 * samples.size()));
  out.p99 = samples[std::clamp<size_t>(rank, 1, samples.size()) - 1];
  return out;
}

FrameError compare_images(const ShadeImage& image, const ShadeImage& reference) {
  FrameError out;
  std::vector<double> errors;
  std::vector<uint8_t> both(kFramePixels, 0);
  for (int i = 0; i < kFramePixels; ++i) {
    const bool a = image.covered[i] != 0, b = reference.covered[i] != 0;
    out.covered_either += a || b;
    if (!(a && b)) continue;
    both[i] = 1;
    errors.push_back(std::abs(image.shade[i] - reference.shade[i]));
    if (!image.ramp.empty() && !reference.ramp.empty() && image.ramp[i] != reference.ramp[i]) ++out.ramp_mismatch;
  }
  out.covered_both = static_cast<int>(errors.size());
  out.coverage_mismatch_percent =
      out.covered_either == 0
          ? 0.0
          : 100.0 * (out.covered_either - out.covered_both) / out.covered_either;
  out.shade = error_stats(std::move(errors));

  // 4x4 windows both cover entirely, from summed-area tables of the two images.
  constexpr int kBox = 4;
  constexpr int kW = kFrameWidth + 1;
  std::vector<double> sum_a(kW * (kFrameHeight + 1), 0), sum_b(sum_a.size(), 0);
  std::vector<int> sum_n(sum_a.size(), 0);
  for (int y = 0; y < kFrameHeight; ++y) {
    for (int x = 0; x < kFrameWidth; ++x) {
      const int i = y * kFrameWidth + x, s = (y + 1) * kW + x + 1;
      const double a = both[i] ? image.shade[i] : 0, b = both[i] ? reference.shade[i] : 0;
      sum_a[s] = a + sum_a[s - 1] + sum_a[s - kW] - sum_a[s - kW - 1];
      sum_b[s] = b + sum_b[s - 1] + sum_b[s - kW] - sum_b[s - kW - 1];
      sum_n[s] = both[i] + sum_n[s - 1] + sum_n[s - kW] - sum_n[s - kW - 1];
    }
  }
  auto box = [&](const auto& t, int x, int y) {
    return t[(y + kBox) * kW + x + kBox] - t[y * kW + x + kBox] - t[(y + kBox) * kW + x] +
           t[y * kW + x];
  };
  std::vector<double> windows;
  for (int y = 0; y + kBox <= kFrameHeight; ++y)
    for (int x = 0; x + kBox <= kFrameWidth; ++x)
      if (box(sum_n, x, y) == kBox * kBox)
        windows.push_back(std::abs(box(sum_a, x, y) - box(sum_b, x, y)) / (kBox * kBox));
  out.box = error_stats(std::move(windows));
  return out;
}

double angle_degrees(const Vec3d& a, const Vec3d& b) {
  const double c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) /
                   std::sqrt((a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) *
                             (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]));
  // atan2 of |a x b| and a.b keeps small angles accurate, where acos does not.
  const double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2],
               cz = a[0] * b[1] - a[1] * b[0];
  const double s = std::sqrt(cx * cx + cy * cy + cz * cz) /
                   std::sqrt((a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) *
                             (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]));
  return std::atan2(s, c) * 180.0 / 3.14159265358979323846;
}

}  // namespace mode13
