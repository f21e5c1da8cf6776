// Text metadata carried inside output files, and the check that a file on disk is whole.
//
// Contract: every image and AOV writer takes a FileMetadata, a list of text key/value pairs
// written in order: in a PNG as tEXt chunks (key 1-79 bytes, no NUL in key or value), in an
// OpenEXR file as string attributes (an existing attribute of the same name is replaced),
// in formats through OpenImageIO as string attributes. readFileMetadata(path) returns the
// pairs of a PNG (every tEXt, zTXt and iTXt chunk, in file order) or an OpenEXR file (every
// string attribute, in the header's order: sorted by name, so including ffraster's own
// "ffraster/..." attributes) only when the whole file decodes: a PNG's every row and chunk
// CRC and the zlib Adler-32, an EXR's every scan line. Anything else (missing, truncated,
// corrupt, another format) gives std::nullopt; it never throws for a bad file.
#ifndef FFRASTER_IO_FILE_METADATA_H
#define FFRASTER_IO_FILE_METADATA_H

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ffraster {

using FileMetadata = std::vector<std::pair<std::string, std::string>>;

std::optional<FileMetadata> readFileMetadata(const std::string& path);

}  // namespace ffraster

#endif  // FFRASTER_IO_FILE_METADATA_H
