// Progress: see progress.h for the contract.
#include <apps/progress.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unistd.h>

namespace ffraster {

namespace {

constexpr int kBarWidth = 20;

std::string bar(int done, int total) {
  const int filled = total > 0 ? int(std::int64_t(kBarWidth) * done / total) : kBarWidth;
  return "[" + std::string(filled, '#') + std::string(kBarWidth - filled, '-') + "]";
}

std::string minutesSeconds(double seconds) {
  const long whole = std::lround(std::max(0.0, seconds));
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld", whole / 60, whole % 60);
  return text;
}

}  // namespace

std::string formatProgress(int done, int total, double elapsed_seconds) {
  char counts[64];
  std::snprintf(counts, sizeof counts, " %d/%d frames", done, total);
  std::string line = bar(done, total) + counts;
  if (done > 0 && elapsed_seconds > 0.0) {
    const double rate = done / elapsed_seconds;
    char rate_text[48];
    std::snprintf(rate_text, sizeof rate_text, "  %.2f frames/s", rate);
    line += rate_text;
    line += "  ETA " + minutesSeconds((total - done) / rate);
  }
  return line;
}

bool progressWanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(int total, bool enabled, std::FILE* stream)
    : total_(total), enabled_(enabled), stream_(stream), start_(std::chrono::steady_clock::now()) {
  draw();
}

void ProgressBar::frameDone() {
  ++done_;
  draw();
}

void ProgressBar::finish() {
  if (!enabled_) return;
  std::fputc('\n', stream_);
  std::fflush(stream_);
  enabled_ = false;
}

void ProgressBar::draw() const {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // \33[K clears what a longer previous line left behind.
  std::fprintf(stream_, "\r%s\33[K", formatProgress(done_, total_, elapsed).c_str());
  std::fflush(stream_);
}

}  // namespace ffraster
