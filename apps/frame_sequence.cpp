// Frame sequences: see frame_sequence.h for the contract.
#include <apps/frame_sequence.h>

#include <raster/det_math.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <regex>

namespace ffraster {

namespace {

// A run of '#', or "%d" / "%0Nd" / "%Nd".
const std::regex& framePatternRegex() {
  static const std::regex pattern(R"(#+|%(0?[0-9]+)?d)");
  return pattern;
}

int parseFrameNumber(const std::string& digits, const std::string& whole) {
  int value = 0;
  const char* end = digits.data() + digits.size();
  const auto [stop, error] = std::from_chars(digits.data(), end, value);
  if (error != std::errc() || stop != end) {
    throw FrameSequenceError("frame number '" + digits + "' in '" + whole + "' is out of range");
  }
  return value;
}

std::string formatFrame(const std::string& pattern, int frame) {
  const std::string format = pattern[0] == '#' ? "%0" + std::to_string(pattern.size()) + "d" : pattern;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format.c_str(), frame);
  return buffer;
}

}  // namespace

FrameRange parseFrameRange(const std::string& text) {
  static const std::regex range_syntax(R"(([0-9]+)(?:-([0-9]+))?)");
  std::smatch match;
  if (!std::regex_match(text, match, range_syntax)) {
    throw FrameSequenceError("frame range '" + text + "' is not A-B or N (frames are numbers >= 0)");
  }
  FrameRange range;
  range.first = parseFrameNumber(match[1].str(), text);
  range.last = match[2].matched ? parseFrameNumber(match[2].str(), text) : range.first;
  if (range.last < range.first) {
    throw FrameSequenceError("frame range '" + text + "' ends before it starts");
  }
  return range;
}

Shard parseShard(const std::string& text) {
  static const std::regex shard_syntax(R"(([0-9]+)/([0-9]+))");
  std::smatch match;
  if (!std::regex_match(text, match, shard_syntax)) {
    throw FrameSequenceError("shard '" + text + "' is not I/N");
  }
  Shard shard;
  shard.index = parseFrameNumber(match[1].str(), text);
  shard.count = parseFrameNumber(match[2].str(), text);
  if (shard.count < 1 || shard.index >= shard.count) {
    throw FrameSequenceError("shard '" + text + "' needs 0 <= I < N");
  }
  return shard;
}

std::vector<int> shardFrames(const FrameRange& range, const Shard& shard) {
  std::vector<int> frames;
  for (long long f = (long long)range.first + shard.index; f <= range.last; f += shard.count) {
    frames.push_back(int(f));
  }
  return frames;
}

double orbitAngleDegrees(const FrameRange& range, double degrees, int frame) {
  return degrees * double(frame - range.first) / double(range.count());
}

Camera orbitCamera(const Camera& camera, double angle_degrees) {
  // detCos/detSin, not libm: the orbit camera is part of the deterministic output.
  const double radians = angle_degrees * (kPi / 180.0);
  const double c = detCos(radians), s = detSin(radians);
  // Rodrigues' rotation about the unit axis u, the offset split into its part along u (kept)
  // and across it (turned): for u = +z this is exactly (c x - s y, s x + c y, z).
  const glm::dvec3 u = glm::normalize(glm::dvec3(camera.up));
  const glm::dvec3 center(camera.center);
  const glm::dvec3 offset = glm::dvec3(camera.eye) - center;
  const glm::dvec3 along = u * glm::dot(u, offset);
  const glm::dvec3 across = offset - along;
  const glm::dvec3 turned_across = c * across + s * glm::cross(u, across);
  Camera turned = camera;
  turned.eye = glm::vec3(center + (turned_across + along));
  return turned;  // up is the axis: it stays as given
}

bool hasFramePattern(const std::string& path) {
  return std::regex_search(path, framePatternRegex());
}

std::string expandFramePattern(const std::string& path, int frame) {
  std::string expanded;
  auto last = path.cbegin();
  for (std::sregex_iterator it(path.begin(), path.end(), framePatternRegex()), end; it != end; ++it) {
    expanded.append(last, path.cbegin() + it->position());
    expanded += formatFrame(it->str(), frame);
    last = path.cbegin() + it->position() + it->length();
  }
  expanded.append(last, path.cend());
  return expanded;
}

}  // namespace ffraster
