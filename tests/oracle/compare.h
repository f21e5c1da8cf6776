// Image comparison for the conformance oracle: how far ffraster's RGBA8 image is from
// OpenGL's, in the figures the conformance thresholds are stated in.
//
// Contract: both images are RGBA8, width * height * 4 bytes, same size, same row order.
// A pixel is "identical" when all four channels are equal, "within 1" when every channel
// differs by at most 1 (of 255). A pixel is "covered" when its alpha is non-zero (the
// conformance scenes clear to alpha 0 and draw alpha 1); a "coverage mismatch" is a pixel
// covered in one image and not the other. max_diff is the largest channel difference among
// pixels covered in both, at max_diff_x/y (row 0 = first row of the buffers). Up to
// kMaxExamples coverage mismatches and colour differences are kept as examples, in
// scan order. Percentages are of all width * height pixels, except percentIdenticalCovered
// (of the pixels covered in both).
#ifndef FFRASTER_TESTS_ORACLE_COMPARE_H
#define FFRASTER_TESTS_ORACLE_COMPARE_H

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ffraster::oracle {

struct PixelExample {
  int x = 0;
  int y = 0;
  std::array<std::uint8_t, 4> a{};  // the first image's pixel (ffraster)
  std::array<std::uint8_t, 4> b{};  // the second image's pixel (OpenGL)
};

struct ImageComparison {
  int width = 0;
  int height = 0;
  std::int64_t pixels = 0;
  std::int64_t identical = 0;
  std::int64_t within_one = 0;
  std::int64_t coverage_mismatch = 0;
  std::int64_t covered_only_a = 0;
  std::int64_t covered_only_b = 0;
  std::int64_t covered_both = 0;
  std::int64_t identical_covered = 0;  // covered in both and identical
  int max_diff = 0;  // among pixels covered in both
  int max_diff_x = -1;
  int max_diff_y = -1;
  std::vector<PixelExample> coverage_examples;
  std::vector<PixelExample> color_examples;  // covered in both, some channel differs

  double percentIdentical() const { return percent(identical); }
  double percentWithinOne() const { return percent(within_one); }
  double percentCoverageMismatch() const { return percent(coverage_mismatch); }
  // Of the pixels covered in both: the stricter figure, not diluted by the background.
  double percentIdenticalCovered() const {
    return covered_both == 0 ? 100.0 : 100.0 * double(identical_covered) / double(covered_both);
  }

 private:
  double percent(std::int64_t n) const {
    return pixels == 0 ? 100.0 : 100.0 * double(n) / double(pixels);
  }
};

inline constexpr std::size_t kMaxExamples = 16;

ImageComparison compareImages(int width, int height, const std::vector<std::uint8_t>& a,
                              const std::vector<std::uint8_t>& b);

// One line of figures: "identical 99.93 %, within 1 100.000 %, coverage 0.0012 % (...)".
std::string summarize(const ImageComparison& c);
// The examples, one a line: "(x, y) ffraster r g b a vs opengl r g b a".
std::string describeExamples(const ImageComparison& c);

// An RGBA8 image showing where a and b differ: black where identical; grey levels of the
// colour difference amplified by `gain` where covered in both; red where only a is covered,
// green where only b is covered. Alpha 255 everywhere.
std::vector<std::uint8_t> differenceImage(int width, int height,
                                          const std::vector<std::uint8_t>& a,
                                          const std::vector<std::uint8_t>& b, int gain = 32);

}  // namespace ffraster::oracle

#endif  // FFRASTER_TESTS_ORACLE_COMPARE_H
