// readFileMetadata: the text pairs of a PNG or OpenEXR file that decodes completely; see
// file_metadata.h.
#include <io/file_metadata.h>

#include <io/png_file.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfTestFile.h>

#include <exception>
#include <vector>

namespace ffraster {

namespace {

FileMetadata exrStringAttributes(const Imf::Header& header) {
  FileMetadata pairs;
  for (auto it = header.begin(); it != header.end(); ++it) {
    if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) {
      pairs.emplace_back(it.name(), text->value());
    }
  }
  return pairs;
}

// Reads and decompresses every scan line (into one reused row per channel: y stride 0).
void readAllScanLines(Imf::InputFile& file) {
  const Imath::Box2i window = file.header().dataWindow();
  const std::size_t width = std::size_t(window.max.x - window.min.x + 1);
  Imf::FrameBuffer rows;
  std::vector<std::vector<float>> storage;
  for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
    storage.emplace_back(width);
    char* origin = reinterpret_cast<char*>(storage.back().data() - window.min.x);
    rows.insert(it.name(), Imf::Slice(Imf::FLOAT, origin, sizeof(float), 0, it.channel().xSampling,
                                      it.channel().ySampling));
  }
  file.setFrameBuffer(rows);
  file.readPixels(window.min.y, window.max.y);
}

std::optional<FileMetadata> readExrMetadata(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str(), 1);
    readAllScanLines(file);
    return exrStringAttributes(file.header());
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

std::optional<FileMetadata> readFileMetadata(const std::string& path) {
  if (hasPngSignature(path)) {
    try {
      return readPng(path).text;
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  bool tiled = false;
  if (Imf::isOpenExrFile(path.c_str(), tiled) && !tiled) return readExrMetadata(path);
  return std::nullopt;
}

}  // namespace ffraster
