// Image comparison: the statistics of a golden-image test and of `ffraster diff`.
//
// Contract: compareImages compares two RGBA8 images of the same size channel by channel
// and reports how many pixels differ at all, how many differ by more than a threshold
// (in 8-bit steps), the largest difference and the first pixel where it occurs.
// differenceImage makes an amplified picture of the differences for a reviewer.
#ifndef FFRASTER_SCENE_IMAGE_COMPARE_H
#define FFRASTER_SCENE_IMAGE_COMPARE_H

#include <scene/image_file.h>

#include <cstdint>
#include <string>

namespace ffraster {

struct ImageDifference {
  bool same_size = true;
  std::uint64_t pixels = 0;
  std::uint64_t differing_pixels = 0;        // any channel differs
  std::uint64_t pixels_above_threshold = 0;  // some channel differs by more than the threshold
  int max_difference = 0;                    // in 8-bit steps, over all channels
  int max_x = -1, max_y = -1;                // first pixel with max_difference
  double mean_difference = 0.0;              // mean absolute channel difference, 8-bit steps

  bool identical() const { return same_size && differing_pixels == 0; }
  double percentAboveThreshold() const {
    return pixels ? 100.0 * double(pixels_above_threshold) / double(pixels) : 0.0;
  }
  std::string summary() const;
};

ImageDifference compareImages(const Rgba8Image& a, const Rgba8Image& b, int threshold = 0);
// |a - b| per channel times `gain`, opaque; same size as the inputs.
Rgba8Image differenceImage(const Rgba8Image& a, const Rgba8Image& b, int gain = 16);
Rgba8Image imageFromFramebuffer(const Framebuffer& framebuffer);

}  // namespace ffraster

#endif  // FFRASTER_SCENE_IMAGE_COMPARE_H
