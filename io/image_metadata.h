// Image metadata: string key/value pairs recorded in an output file, and read back only
// from a file that decodes completely. Stand-in until io's own metadata API lands.
//
// Contract: ImageMetadata entries are written by writeImage (PNG: one tEXt chunk each;
// EXR: one string attribute each) and writeAovFile (EXR string attributes).
// readCompleteImageMetadata(path) returns the file's string attributes only when the file
// exists, its format is known (by extension) and every pixel of it decodes; a missing,
// truncated or otherwise damaged file gives std::nullopt. It never throws.
#ifndef FFRASTER_IO_IMAGE_METADATA_H
#define FFRASTER_IO_IMAGE_METADATA_H

#include <map>
#include <optional>
#include <string>

namespace ffraster {

using ImageMetadata = std::map<std::string, std::string>;

std::optional<ImageMetadata> readCompleteImageMetadata(const std::string& path);

}  // namespace ffraster

#endif  // FFRASTER_IO_IMAGE_METADATA_H
