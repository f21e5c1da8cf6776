// Image comparison: see image_compare.h for the contract.
#include <scene/image_compare.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

namespace ffraster {

ImageDifference compareImages(const Rgba8Image& a, const Rgba8Image& b, int threshold) {
  ImageDifference d;
  if (a.width != b.width || a.height != b.height) {
    d.same_size = false;
    return d;
  }
  d.pixels = std::uint64_t(a.width) * std::uint64_t(a.height);
  std::uint64_t sum = 0;
  for (std::uint64_t i = 0; i < d.pixels; ++i) {
    int pixel_max = 0;
    for (int c = 0; c < 4; ++c) {
      const int diff = std::abs(int(a.pixels[i * 4 + c]) - int(b.pixels[i * 4 + c]));
      sum += std::uint64_t(diff);
      pixel_max = std::max(pixel_max, diff);
    }
    if (pixel_max > 0) ++d.differing_pixels;
    if (pixel_max > threshold) ++d.pixels_above_threshold;
    if (pixel_max > d.max_difference) {
      d.max_difference = pixel_max;
      d.max_x = int(i % std::uint64_t(a.width));
      d.max_y = int(i / std::uint64_t(a.width));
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
        << "); mean channel difference " << mean_difference;
  }
  return out.str();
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
  return {framebuffer.width(), framebuffer.height(), framebuffer.color()};
}

}  // namespace ffraster
