// Image comparison: see image_compare.h for the contract.
#include <apps/image_compare.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace ffraster {

namespace {

int channelDifference(const Rgba8Image& a, const Rgba8Image& b, std::uint64_t pixel, int c) {
  return std::abs(int(a.pixels[pixel * 4 + c]) - int(b.pixels[pixel * 4 + c]));
}

// The first channel holding the pixel's largest difference.
int largestChannel(const Rgba8Image& a, const Rgba8Image& b, std::uint64_t pixel) {
  int best = 0;
  for (int c = 1; c < 4; ++c) {
    if (channelDifference(a, b, pixel, c) > channelDifference(a, b, pixel, best)) best = c;
  }
  return best;
}

// More than `percent` % of `pixels`, as idiff counts: count > percent / 100 * pixels.
bool exceedsPercent(std::uint64_t count, double percent, std::uint64_t pixels) {
  return double(count) > percent / 100.0 * double(pixels);
}

// The counts of pixels [begin, end), with the sum of their channel differences.
struct PartDifference {
  ImageDifference d;
  std::uint64_t sum = 0;
};

PartDifference comparePixels(const Rgba8Image& a, const Rgba8Image& b, int threshold, std::uint64_t begin,
                             std::uint64_t end) {
  PartDifference part;
  ImageDifference& d = part.d;
  d.pixels = end - begin;
  std::uint64_t& sum = part.sum;
  for (std::uint64_t i = begin; i < end; ++i) {
    int pixel_max = 0;
    for (int c = 0; c < 4; ++c) {
      const int diff = channelDifference(a, b, i, c);
      sum += std::uint64_t(diff);
      pixel_max = std::max(pixel_max, diff);
    }
    if (pixel_max > 0) ++d.differing_pixels;
    if (pixel_max > threshold) ++d.pixels_above_threshold;
    ++d.histogram[std::size_t(pixel_max)];
    if (pixel_max > d.max_difference) {
      d.max_difference = pixel_max;
      d.max_x = int(i % std::uint64_t(a.width));
      d.max_y = int(i / std::uint64_t(a.width));
      d.max_channel = largestChannel(a, b, i);
    }
  }
  return part;
}

}  // namespace

// Fixed stretches of pixels compared in parallel and merged in order, so the first pixel
// with the largest difference is the one a single pass finds, for any thread count.
ImageDifference compareImages(const Rgba8Image& a, const Rgba8Image& b, int threshold) {
  ImageDifference d;
  if (a.width != b.width || a.height != b.height) {
    d.same_size = false;
    return d;
  }
  const std::uint64_t pixels = std::uint64_t(a.width) * std::uint64_t(a.height);
  constexpr std::uint64_t kStretch = std::uint64_t{1} << 16;
  std::vector<PartDifference> parts(std::size_t((pixels + kStretch - 1) / kStretch));
  tbb::parallel_for(std::size_t(0), parts.size(), [&](std::size_t k) {
    parts[k] = comparePixels(a, b, threshold, k * kStretch, std::min(pixels, (k + 1) * kStretch));
  });
  std::uint64_t sum = 0;
  for (const PartDifference& whole_part : parts) {
    const ImageDifference& part = whole_part.d;
    d.pixels += part.pixels;
    d.differing_pixels += part.differing_pixels;
    d.pixels_above_threshold += part.pixels_above_threshold;
    for (std::size_t k = 0; k < d.histogram.size(); ++k) d.histogram[k] += part.histogram[k];
    sum += whole_part.sum;
    if (part.max_difference > d.max_difference) {
      d.max_difference = part.max_difference;
      d.max_x = part.max_x;
      d.max_y = part.max_y;
      d.max_channel = part.max_channel;
    }
  }
  d.mean_difference = d.pixels ? double(sum) / double(d.pixels * 4) : 0.0;
  return d;
}

std::string ImageDifference::summary() const {
  std::ostringstream out;
  if (!same_size) return "images differ in size";
  out << differing_pixels << " of " << pixels << " pixels differ";
  if (differing_pixels) {
    out << "; largest difference " << max_difference << "/255 at (" << max_x << ", " << max_y
        << ", " << "RGBA"[max_channel] << "); mean channel difference " << mean_difference;
  }
  return out.str();
}

std::uint64_t ImageDifference::pixelsAbove(double threshold) const {
  std::uint64_t count = 0;
  for (std::size_t d = 1; d < histogram.size(); ++d) {
    if (double(d) / 255.0 > threshold) count += histogram[d];
  }
  return count;
}

CompareVerdict judgeDifference(const ImageDifference& difference, const CompareThresholds& thresholds) {
  if (!difference.same_size) return CompareVerdict::kDifferentSize;
  const std::uint64_t pixels = difference.pixels;
  if (exceedsPercent(difference.pixelsAbove(thresholds.fail), thresholds.fail_percent, pixels)) {
    return CompareVerdict::kFailure;
  }
  if (exceedsPercent(difference.pixelsAbove(thresholds.warn), thresholds.warn_percent, pixels)) {
    return CompareVerdict::kWarning;
  }
  return CompareVerdict::kPass;
}

const char* verdictName(CompareVerdict verdict) {
  switch (verdict) {
    case CompareVerdict::kPass: return "PASS";
    case CompareVerdict::kWarning: return "WARNING";
    case CompareVerdict::kFailure: return "FAILURE";
    case CompareVerdict::kDifferentSize: return "FAILURE (images differ in size)";
  }
  return "FAILURE";
}

Rgba8Image differenceImage(const Rgba8Image& a, const Rgba8Image& b, int gain) {
  Rgba8Image out;
  out.width = std::min(a.width, b.width);
  out.height = std::min(a.height, b.height);
  out.pixels.assign(std::size_t(out.width) * out.height * 4, 255);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const std::size_t ia = (std::size_t(y) * a.width + x) * 4, ib = (std::size_t(y) * b.width + x) * 4;
      const std::size_t io = (std::size_t(y) * out.width + x) * 4;
      for (int c = 0; c < 3; ++c) {
        // Alpha differences show in every colour channel so coverage changes are visible.
        const int diff = std::max(std::abs(int(a.pixels[ia + c]) - int(b.pixels[ib + c])),
                                  std::abs(int(a.pixels[ia + 3]) - int(b.pixels[ib + 3])));
        out.pixels[io + c] = std::uint8_t(std::min(255, diff * gain));
      }
    }
  }
  return out;
}

Rgba8Image imageFromFramebuffer(const Framebuffer& framebuffer) {
  const Plane<std::uint8_t>& color = framebuffer.color();
  return {framebuffer.width(), framebuffer.height(), std::vector<std::uint8_t>(color.begin(), color.end())};
}

}  // namespace ffraster
