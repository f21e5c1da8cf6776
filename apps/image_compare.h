// Image comparison: the statistics of a golden-image test and of `ffraster diff`.
//
// Contract: compareImages compares two RGBA8 images of the same size channel by channel
// and reports how many pixels differ at all, how many differ by more than a threshold
// (in 8-bit steps), the largest difference and the first pixel (row-major) where it
// occurs, the mean channel difference, and a histogram of each pixel's largest channel
// difference, from which the count above any other threshold follows exactly.
// judgeDifference applies OpenImageIO idiff's rules to those statistics: thresholds are
// in the image's [0, 1] range (an 8-bit step is 1/255); a pixel exceeds a threshold when
// some channel differs by strictly more than it; the result is FAILURE when more than
// fail_percent % of the pixels exceed `fail` (or the sizes differ), else WARNING when
// more than warn_percent % exceed `warn`, else PASS. The defaults (1e-6, 0 %) are idiff's
// and make any difference of an 8-bit image a failure: exact comparison.
// differenceImage makes an amplified picture of the differences for a reviewer.
#ifndef FFRASTER_APPS_IMAGE_COMPARE_H
#define FFRASTER_APPS_IMAGE_COMPARE_H

#include <io/image_file.h>

#include <array>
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
  int max_channel = -1;                      // 0..3 = R, G, B, A at (max_x, max_y)
  double mean_difference = 0.0;              // mean absolute channel difference, 8-bit steps
  // histogram[d]: pixels whose largest channel difference is d 8-bit steps.
  std::array<std::uint64_t, 256> histogram{};

  bool identical() const { return same_size && differing_pixels == 0; }
  double percentAboveThreshold() const {
    return pixels ? 100.0 * double(pixels_above_threshold) / double(pixels) : 0.0;
  }
  // Pixels with some channel differing by more than `threshold` in [0, 1] units (step 1/255).
  std::uint64_t pixelsAbove(double threshold) const;
  std::string summary() const;
};

ImageDifference compareImages(const Rgba8Image& a, const Rgba8Image& b, int threshold = 0);

// idiff's verdicts; the values are idiff's error codes (idiff 2.4 exits 2 for a size mismatch).
enum class CompareVerdict { kPass = 0, kWarning = 1, kFailure = 2, kDifferentSize = 3 };

struct CompareThresholds {
  double fail = 1e-6;        // idiff -fail
  double fail_percent = 0;   // idiff -failpercent
  double warn = 1e-6;        // idiff -warn
  double warn_percent = 0;   // idiff -warnpercent
};

CompareVerdict judgeDifference(const ImageDifference& difference, const CompareThresholds& thresholds);
const char* verdictName(CompareVerdict verdict);  // "PASS", "WARNING", "FAILURE", ...

// |a - b| per channel times `gain`, opaque; same size as the inputs.
Rgba8Image differenceImage(const Rgba8Image& a, const Rgba8Image& b, int gain = 16);
Rgba8Image imageFromFramebuffer(const Framebuffer& framebuffer);

}  // namespace ffraster

#endif  // FFRASTER_APPS_IMAGE_COMPARE_H
