// Progress: a one-line progress bar for image sequences (frames done, rate, time left).
//
// Contract: formatProgress is a pure function of (done, total, elapsed seconds), e.g.
// "[##########----------]  12/24 frames  1.9 frames/s  ETA 0:06"; rate and ETA are shown once
// a frame is done. ProgressBar draws that line with a carriage return on `stream` after each
// frame and ends it with a newline; it draws nothing when constructed disabled. Use
// progressWanted(quiet) to decide: stderr is a terminal and the user did not ask for quiet.
#ifndef FFRASTER_APPS_PROGRESS_H
#define FFRASTER_APPS_PROGRESS_H

#include <chrono>
#include <cstdio>
#include <string>

namespace ffraster {

std::string formatProgress(int done, int total, double elapsed_seconds);
bool progressWanted(bool quiet);

class ProgressBar {
 public:
  ProgressBar(int total, bool enabled, std::FILE* stream = stderr);
  void frameDone();
  void finish();

 private:
  void draw() const;

  int total_;
  int done_ = 0;
  bool enabled_;
  std::FILE* stream_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace ffraster

#endif  // FFRASTER_APPS_PROGRESS_H
