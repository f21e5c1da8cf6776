// Image comparison (see compare.h).
#include <tests/oracle/compare.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace ffraster::oracle {
namespace {

int channelDifference(const std::uint8_t* p, const std::uint8_t* q) {
  int d = 0;
  for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(p[c]) - int(q[c])));
  return d;
}

PixelExample example(int x, int y, const std::uint8_t* p, const std::uint8_t* q) {
  PixelExample e;
  e.x = x;
  e.y = y;
  std::copy(p, p + 4, e.a.begin());
  std::copy(q, q + 4, e.b.begin());
  return e;
}

void checkSizes(int width, int height, const std::vector<std::uint8_t>& a,
                const std::vector<std::uint8_t>& b) {
  const std::size_t bytes = std::size_t(width) * std::size_t(height) * 4;
  if (width < 0 || height < 0 || a.size() != bytes || b.size() != bytes) {
    throw std::invalid_argument("compareImages: images are not both width x height RGBA8");
  }
}

std::string rgba(const std::array<std::uint8_t, 4>& p) {
  char text[32];
  std::snprintf(text, sizeof text, "%3d %3d %3d %3d", p[0], p[1], p[2], p[3]);
  return text;
}

}  // namespace

ImageComparison compareImages(int width, int height, const std::vector<std::uint8_t>& a,
                              const std::vector<std::uint8_t>& b) {
  checkSizes(width, height, a, b);
  ImageComparison c;
  c.width = width;
  c.height = height;
  c.pixels = std::int64_t(width) * height;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = (std::size_t(y) * width + x) * 4;
      const std::uint8_t* p = a.data() + i;
      const std::uint8_t* q = b.data() + i;
      const int d = channelDifference(p, q);
      c.identical += d == 0;
      c.within_one += d <= 1;
      const bool covered_a = p[3] != 0;
      const bool covered_b = q[3] != 0;
      if (covered_a != covered_b) {
        ++c.coverage_mismatch;
        ++(covered_a ? c.covered_only_a : c.covered_only_b);
        if (c.coverage_examples.size() < kMaxExamples) {
          c.coverage_examples.push_back(example(x, y, p, q));
        }
        continue;
      }
      if (!covered_a) continue;
      ++c.covered_both;
      c.identical_covered += d == 0;
      if (d > c.max_diff) {
        c.max_diff = d;
        c.max_diff_x = x;
        c.max_diff_y = y;
      }
      if (d > 0 && c.color_examples.size() < kMaxExamples) {
        c.color_examples.push_back(example(x, y, p, q));
      }
    }
  }
  return c;
}

std::string summarize(const ImageComparison& c) {
  char text[256];
  std::snprintf(text, sizeof text,
                "identical %.4f %%, within 1 %.4f %%, coverage mismatch %.4f %% "
                "(%lld px: %lld only ffraster, %lld only OpenGL), max diff %d at (%d, %d), "
                "%lld px covered in both, %.4f %% of them identical",
                c.percentIdentical(), c.percentWithinOne(), c.percentCoverageMismatch(),
                static_cast<long long>(c.coverage_mismatch),
                static_cast<long long>(c.covered_only_a),
                static_cast<long long>(c.covered_only_b), c.max_diff, c.max_diff_x,
                c.max_diff_y, static_cast<long long>(c.covered_both),
                c.percentIdenticalCovered());
  return text;
}

std::string describeExamples(const ImageComparison& c) {
  std::ostringstream out;
  for (const PixelExample& e : c.coverage_examples) {
    out << "  coverage (" << e.x << ", " << e.y << "): ffraster " << rgba(e.a) << "  opengl "
        << rgba(e.b) << "\n";
  }
  for (const PixelExample& e : c.color_examples) {
    out << "  colour   (" << e.x << ", " << e.y << "): ffraster " << rgba(e.a) << "  opengl "
        << rgba(e.b) << "\n";
  }
  return out.str();
}

std::vector<std::uint8_t> differenceImage(int width, int height,
                                          const std::vector<std::uint8_t>& a,
                                          const std::vector<std::uint8_t>& b, int gain) {
  checkSizes(width, height, a, b);
  std::vector<std::uint8_t> out(a.size(), 0);
  for (std::size_t i = 0; i < a.size(); i += 4) {
    const bool covered_a = a[i + 3] != 0;
    const bool covered_b = b[i + 3] != 0;
    std::uint8_t* o = out.data() + i;
    o[3] = 255;
    if (covered_a && !covered_b) {
      o[0] = 255;
    } else if (covered_b && !covered_a) {
      o[1] = 255;
    } else {
      const int level = std::min(255, channelDifference(a.data() + i, b.data() + i) * gain);
      o[0] = o[1] = o[2] = std::uint8_t(level);
    }
  }
  return out;
}

}  // namespace ffraster::oracle
