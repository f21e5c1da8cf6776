// Frame sequences: frame ranges, shards of a range, turntable cameras and the VFX file-name
// patterns of an image sequence.
//
// Contract:
//  * parseFrameRange accepts "A-B" (0 <= A <= B) or a single "N" (the range N-N); anything
//    else (B < A, negative numbers, junk, overflow) throws FrameSequenceError.
//  * parseShard accepts "I/N" with 0 <= I < N; shardFrames(range, shard) lists, in order,
//    the frames f of the range with (f - A) % N == I, so the N shards partition the range.
//  * orbitAngleDegrees(range, degrees, f) = degrees * (f - A) / (B - A + 1): a 360 degree
//    turntable ends one step short of where it started, so the sequence loops without a
//    duplicated frame. orbitCamera turns the eye by that angle about the axis camera.up
//    through camera.center (counter-clockwise seen from the tip of up: the object appears to
//    turn clockwise), so a Y-up model turns upright; up stays as given. For up = +z the eye
//    is exactly (c x - s y, s x + c y, z) about the centre, a turn about world z.
//  * A frame pattern is a run of '#' (one digit of zero padding each: "out.####.png" gives
//    "out.0007.png") or a printf integer conversion "%d" / "%0Nd". expandFramePattern
//    replaces every pattern in the path by the frame number; a path without one is returned
//    unchanged.
#ifndef FFRASTER_APPS_FRAME_SEQUENCE_H
#define FFRASTER_APPS_FRAME_SEQUENCE_H

#include <scene/scene.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace ffraster {

struct FrameSequenceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FrameRange {
  int first = 0;
  int last = 0;
  int count() const { return last - first + 1; }
};

struct Shard {
  int index = 0;  // 0-based
  int count = 1;
};

FrameRange parseFrameRange(const std::string& text);
Shard parseShard(const std::string& text);
std::vector<int> shardFrames(const FrameRange& range, const Shard& shard);

double orbitAngleDegrees(const FrameRange& range, double degrees, int frame);
Camera orbitCamera(const Camera& camera, double angle_degrees);

bool hasFramePattern(const std::string& path);
std::string expandFramePattern(const std::string& path, int frame);

}  // namespace ffraster

#endif  // FFRASTER_APPS_FRAME_SEQUENCE_H
