// OpenEXR scan-line files: see exr_file.h for the contract.
#include <io/exr_file.h>

#include <io/file_writer.h>
#include <io/image_file.h>
#include <raster/huge_pages.h>

#include <OpenEXR/ImfBoxAttribute.h>
#include <OpenEXR/ImfChromaticitiesAttribute.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <OpenEXR/openexr.h>
#include <libdeflate.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "EXR chunks are packed in the machine's byte order, which must be OpenEXR's (little-endian)"
#endif

namespace ffraster {

std::size_t bytesPerSample(ExrPixelType type) { return type == ExrPixelType::kHalf ? 2 : 4; }

namespace {

std::vector<const ExrChannel*> sortedByName(const std::vector<ExrChannel>& channels) {
  std::vector<const ExrChannel*> sorted;
  for (const ExrChannel& channel : channels) sorted.push_back(&channel);
  std::sort(sorted.begin(), sorted.end(), [](const ExrChannel* a, const ExrChannel* b) { return a->name < b->name; });
  return sorted;
}

// --- Chunks: packing and OpenEXR's ZIP --------------------------------------------------

// One chunk in flight: its buffers and deflate state, reused by every chunk that takes
// this slot. encode() leaves what the file gets in bytes()/size().
class ChunkEncoder {
 public:
  ChunkEncoder(const std::vector<const ExrChannel*>& channels, int width, ExrCompression compression)
      : channels_(channels), width_(width), compression_(compression) {}

  void encode(int first_row, int rows) {
    std::size_t size = 0;
    for (const ExrChannel* channel : channels_) size += rowBytes(*channel) * std::size_t(rows);
    out_.resize(size);
    if (compression_ == ExrCompression::kNone || size == 0) {
      packRows(first_row, rows, out_.data());
      size_ = size;
      return;
    }
    split_.resize(size);
    splitAndPredictRows(first_row, rows, size);
    deflate(size);
    if (size_ == 0 || size_ >= size) {  // not smaller: the chunk is stored as it is (readers
      packRows(first_row, rows, out_.data());  // tell the two apart by the size)
      size_ = size;
    }
  }
  const std::uint8_t* bytes() const { return out_.data(); }
  std::size_t size() const { return size_; }

 private:
  std::size_t rowBytes(const ExrChannel& channel) const { return std::size_t(width_) * bytesPerSample(channel.type); }

  // The chunk as the file stores it uncompressed: row by row, each row every channel's
  // values in name order.
  void packRows(int first_row, int rows, std::uint8_t* out) {
    for (int y = first_row; y < first_row + rows; ++y) {
      for (const ExrChannel* channel : channels_) {
        fillAligned(*channel, y, out);
        out += rowBytes(*channel);
      }
    }
  }

  // fill() stores whole samples, so it gets storage aligned for them: a row that follows a
  // HALF row of odd width is filled into the row buffer and copied.
  void fillAligned(const ExrChannel& channel, int y, std::uint8_t* out) {
    if (reinterpret_cast<std::uintptr_t>(out) % bytesPerSample(channel.type) == 0) {
      channel.fill(y, out);
      return;
    }
    row_.resize(rowBytes(channel));
    channel.fill(y, row_.data());
    std::memcpy(out, row_.data(), row_.size());
  }

  // OpenEXR's ZIP pre-pass over the packed chunk: its even bytes, then its odd ones, each
  // byte then replaced by its difference from the one before it in that order, plus 128
  // (mod 256). Every channel row starts at an even offset, so each is split and
  // differenced on its own, from a row buffer that stays in the first-level cache, without
  // packing the chunk first; the loop has no carried dependency, so it vectorises. The odd
  // half's first byte follows the even half's last one, known only at the end.
  void splitAndPredictRows(int first_row, int rows, std::size_t size) {
    std::uint8_t* even = split_.data();
    std::uint8_t* odd = split_.data() + size / 2;
    std::uint8_t previous_even = 0, previous_odd = 0;
    bool first = true;
    std::uint8_t first_odd = 0;
    for (int y = first_row; y < first_row + rows; ++y) {
      for (const ExrChannel* channel : channels_) {
        const std::size_t pairs = rowBytes(*channel) / 2;
        row_.resize(2 * pairs);
        channel->fill(y, row_.data());
        const std::uint8_t* in = row_.data();
        if (first) first_odd = in[1];
        even[0] = first ? in[0] : std::uint8_t(in[0] - previous_even + 128);  // the first byte stays
        odd[0] = std::uint8_t(in[1] - previous_odd + 128);
        for (std::size_t j = 1; j < pairs; ++j) {
          even[j] = std::uint8_t(in[2 * j] - in[2 * j - 2] + 128);
          odd[j] = std::uint8_t(in[2 * j + 1] - in[2 * j - 1] + 128);
        }
        previous_even = in[2 * pairs - 2];
        previous_odd = in[2 * pairs - 1];
        even += pairs;
        odd += pairs;
        first = false;
      }
    }
    split_[size / 2] = std::uint8_t(first_odd - previous_even + 128);
  }

  // A zlib stream, as OpenEXR's ZIP stores it; size_ 0 if it does not fit in out_.
  void deflate(std::size_t size) {
    if (!compressor_) {
      compressor_.reset(libdeflate_alloc_compressor(kDeflateLevel));
      if (!compressor_) throw std::bad_alloc();
    }
    size_ = libdeflate_zlib_compress(compressor_.get(), split_.data(), size, out_.data(), out_.size());
  }

  const std::vector<const ExrChannel*>& channels_;
  int width_;
  ExrCompression compression_;
  std::vector<std::uint8_t> row_;
  HugePageVector<std::uint8_t> split_;
  HugePageVector<std::uint8_t> out_;  // the packed or the deflated chunk
  std::size_t size_ = 0;
  std::unique_ptr<libdeflate_compressor, decltype(&libdeflate_free_compressor)> compressor_{
      nullptr, &libdeflate_free_compressor};
};

// --- OpenEXRCore: the header and the chunks -----------------------------------------------

// The context's user data: where the bytes go, and the first failure, kept because the
// callbacks are C and must not throw.
struct CoreStream {
  AtomicFile* file;
  std::optional<IoError> io_error;
  std::string message;  // OpenEXRCore's last error message
};

int64_t writeToAtomicFile(exr_const_context_t, void* user_data, const void* buffer, uint64_t size, uint64_t offset,
                          exr_stream_error_func_ptr_t) {
  auto* stream = static_cast<CoreStream*>(user_data);
  try {
    if (stream->file->tell() != offset) stream->file->seek(offset);
    stream->file->write(buffer, std::size_t(size));
    return int64_t(size);
  } catch (const IoError& e) {
    if (!stream->io_error) stream->io_error = e;
    return -1;
  }
}

void keepCoreMessage(exr_const_context_t context, exr_result_t, const char* message) {
  void* user_data = nullptr;
  if (context && exr_get_user_data(context, &user_data) == EXR_ERR_SUCCESS && user_data) {
    static_cast<CoreStream*>(user_data)->message = message;
  }
}

class CoreWriter {
 public:
  CoreWriter(const std::string& path, AtomicFile& file) : path_(path), stream_{&file, {}, {}} {
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.user_data = &stream_;
    init.write_fn = &writeToAtomicFile;
    init.error_handler_fn = &keepCoreMessage;
    check(exr_start_write(&context_, path.c_str(), EXR_WRITE_FILE_DIRECTLY, &init));
  }
  CoreWriter(const CoreWriter&) = delete;
  CoreWriter& operator=(const CoreWriter&) = delete;
  ~CoreWriter() {
    if (context_) exr_finish(&context_);
  }

  exr_context_t context() const { return context_; }
  // The first write failure as the file writer reported it, else OpenEXRCore's message.
  void check(exr_result_t result) {
    if (result == EXR_ERR_SUCCESS) return;
    if (stream_.io_error) throw *stream_.io_error;
    const std::string reason = stream_.message.empty() ? exr_get_default_error_message(result) : stream_.message;
    throw ImageFileError(path_ + ": " + reason);
  }
  // Writes the chunk table; the context is gone after it.
  void finish() { check(exr_finish(&context_)); }

 private:
  std::string path_;
  CoreStream stream_;
  exr_context_t context_ = nullptr;
};

exr_compression_t toCore(ExrCompression compression) {
  switch (compression) {
    case ExrCompression::kZip: return EXR_COMPRESSION_ZIP;
    case ExrCompression::kZips: return EXR_COMPRESSION_ZIPS;
    default: return EXR_COMPRESSION_NONE;
  }
}

exr_pixel_type_t toCore(ExrPixelType type) {
  switch (type) {
    case ExrPixelType::kUint: return EXR_PIXEL_UINT;
    case ExrPixelType::kHalf: return EXR_PIXEL_HALF;
    default: return EXR_PIXEL_FLOAT;
  }
}

void setCoreAttribute(CoreWriter& writer, const ExrAttribute& attribute) {
  const char* name = attribute.name.c_str();
  exr_context_t context = writer.context();
  if (const auto* text = std::get_if<std::string>(&attribute.value)) {
    writer.check(exr_attr_set_string(context, 0, name, text->c_str()));
  } else if (const auto* number = std::get_if<float>(&attribute.value)) {
    writer.check(exr_attr_set_float(context, 0, name, *number));
  } else if (const auto* box = std::get_if<ExrBox2f>(&attribute.value)) {
    const exr_attr_box2f_t value{{box->min_x, box->min_y}, {box->max_x, box->max_y}};
    writer.check(exr_attr_set_box2f(context, 0, name, &value));
  } else if (const auto* c = std::get_if<ExrChromaticities>(&attribute.value)) {
    const exr_attr_chromaticities_t value{c->red_x,  c->red_y,  c->green_x, c->green_y,
                                          c->blue_x, c->blue_y, c->white_x, c->white_y};
    writer.check(exr_attr_set_chromaticities(context, 0, name, &value));
  } else {
    exr_attr_m44f_t value;
    std::copy_n(std::get<ExrMatrix44f>(attribute.value).begin(), 16, value.m);
    writer.check(exr_attr_set_m44f(context, 0, name, &value));
  }
}

void writeCoreHeader(CoreWriter& writer, const ExrScanlineImage& image, const std::vector<const ExrChannel*>& channels) {
  exr_context_t context = writer.context();
  int part = 0;
  writer.check(exr_add_part(context, nullptr, EXR_STORAGE_SCANLINE, &part));
  writer.check(exr_initialize_required_attr_simple(context, part, image.width, image.height,
                                                   toCore(image.compression)));
  for (const ExrChannel* channel : channels) {
    writer.check(exr_add_channel(context, part, channel->name.c_str(), toCore(channel->type),
                                 EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1));  // Imf::Channel's defaults
  }
  for (const ExrAttribute& attribute : image.attributes) setCoreAttribute(writer, attribute);
  // The chunks are packed in our order; OpenEXR's list must be the same.
  const exr_attr_chlist_t* list = nullptr;
  writer.check(exr_get_channels(context, part, &list));
  for (int i = 0; i < list->num_channels; ++i) {
    if (channels[std::size_t(i)]->name != list->entries[i].name.str) {
      throw std::logic_error("OpenEXR orders the channels differently from ffraster");
    }
  }
  writer.check(exr_write_header(context));
}

// Chunks are packed and deflated on the arena's threads, written in order by one. Chunk c
// takes encoder c % encoders.size(), free again by then: parallel_pipeline keeps at most
// encoders.size() chunks in flight, and the writing stage runs in order.
void writeCoreChunks(CoreWriter& writer, const ExrScanlineImage& image, const std::vector<const ExrChannel*>& channels) {
  int rows_per_chunk = 1;
  writer.check(exr_get_scanlines_per_chunk(writer.context(), 0, &rows_per_chunk));
  const int chunks = (image.height + rows_per_chunk - 1) / rows_per_chunk;
  const std::size_t in_flight = std::size_t(tbb::this_task_arena::max_concurrency()) + 1;
  std::vector<ChunkEncoder> encoders;
  encoders.reserve(in_flight);
  while (encoders.size() < in_flight) encoders.emplace_back(channels, image.width, image.compression);
  int next_chunk = 0;
  auto first_row = [&](int chunk) { return chunk * rows_per_chunk; };
  auto encoder_of = [&](int chunk) -> ChunkEncoder& { return encoders[std::size_t(chunk) % encoders.size()]; };
  tbb::parallel_pipeline(
      encoders.size(),
      tbb::make_filter<void, int>(tbb::filter_mode::serial_in_order,
                                  [&](tbb::flow_control& control) {
                                    if (next_chunk == chunks) control.stop();
                                    return next_chunk++;
                                  }) &
          tbb::make_filter<int, int>(tbb::filter_mode::parallel,
                                     [&](int chunk) {
                                       const int rows = std::min(rows_per_chunk, image.height - first_row(chunk));
                                       encoder_of(chunk).encode(first_row(chunk), rows);
                                       return chunk;
                                     }) &
          tbb::make_filter<int, void>(tbb::filter_mode::serial_in_order, [&](int chunk) {
            const ChunkEncoder& encoder = encoder_of(chunk);
            writer.check(exr_write_scanline_chunk(writer.context(), 0, first_row(chunk), encoder.bytes(), encoder.size()));
          }));
}

void writeThroughCore(const std::string& path, const ExrScanlineImage& image) {
  const std::vector<const ExrChannel*> channels = sortedByName(image.channels);
  AtomicFile file(path);
  {
    CoreWriter writer(path, file);
    writeCoreHeader(writer, image, channels);
    writeCoreChunks(writer, image, channels);
    writer.finish();
  }
  file.commit();
}

// --- Imf: the other compressions ------------------------------------------------------------

// zlib's level for DWA's lossless stage (OpenEXR 3.1's default is 4; see docs/aovs.md).
constexpr int kImfZipLevel = 3;

Imf::Compression toImf(ExrCompression compression) {
  static const Imf::Compression table[] = {
      Imf::NO_COMPRESSION, Imf::RLE_COMPRESSION,   Imf::ZIPS_COMPRESSION, Imf::ZIP_COMPRESSION,
      Imf::PIZ_COMPRESSION, Imf::PXR24_COMPRESSION, Imf::B44_COMPRESSION,  Imf::B44A_COMPRESSION,
      Imf::DWAA_COMPRESSION, Imf::DWAB_COMPRESSION};
  return table[static_cast<int>(compression)];
}

Imf::PixelType toImf(ExrPixelType type) {
  switch (type) {
    case ExrPixelType::kUint: return Imf::UINT;
    case ExrPixelType::kHalf: return Imf::HALF;
    default: return Imf::FLOAT;
  }
}

void insertImfAttribute(Imf::Header& header, const ExrAttribute& attribute) {
  if (const auto* text = std::get_if<std::string>(&attribute.value)) {
    header.insert(attribute.name, Imf::StringAttribute(*text));
  } else if (const auto* number = std::get_if<float>(&attribute.value)) {
    header.insert(attribute.name, Imf::FloatAttribute(*number));
  } else if (const auto* box = std::get_if<ExrBox2f>(&attribute.value)) {
    header.insert(attribute.name, Imf::Box2fAttribute(Imath::Box2f({box->min_x, box->min_y}, {box->max_x, box->max_y})));
  } else if (const auto* c = std::get_if<ExrChromaticities>(&attribute.value)) {
    header.insert(attribute.name, Imf::ChromaticitiesAttribute(Imf::Chromaticities(
                                      {c->red_x, c->red_y}, {c->green_x, c->green_y}, {c->blue_x, c->blue_y},
                                      {c->white_x, c->white_y})));
  } else {
    const ExrMatrix44f& m = std::get<ExrMatrix44f>(attribute.value);
    header.insert(attribute.name, Imf::M44fAttribute(Imath::M44f(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8],
                                                                 m[9], m[10], m[11], m[12], m[13], m[14], m[15])));
  }
}

// OpenEXR's output stream over the atomic file writer. OpenEXR writes the line offset table
// from OutputFile's destructor, which swallows exceptions, so the first failure is kept here
// and thrown again after the OutputFile is gone.
class AtomicExrStream : public Imf::OStream {
 public:
  explicit AtomicExrStream(AtomicFile& file) : Imf::OStream(file.target().c_str()), file_(file) {}
  void write(const char c[], int n) override { guard([&] { file_.write(c, std::size_t(n)); }); }
  std::uint64_t tellp() override { return file_.tell(); }
  void seekp(std::uint64_t position) override { guard([&] { file_.seek(position); }); }
  void throwIfFailed() const {
    if (!error_.empty()) throw IoError(error_);
  }

 private:
  template <typename Fn>
  void guard(Fn&& fn) {
    throwIfFailed();
    try {
      fn();
    } catch (const IoError& e) {
      error_ = e.what();
      throw;
    }
  }
  AtomicFile& file_;
  std::string error_;
};

// The scanlines OpenEXR compresses as one block (its line buffer) with `compression`, as
// the file format defines them.
int linesPerBlock(ExrCompression compression) {
  switch (compression) {
    case ExrCompression::kZip:
    case ExrCompression::kPxr24: return 16;
    case ExrCompression::kPiz:
    case ExrCompression::kB44:
    case ExrCompression::kB44a:
    case ExrCompression::kDwaa: return 32;
    case ExrCompression::kDwab: return 256;
    default: return 1;
  }
}

// A band of rows, every channel's rows [first_row, first_row + rows) in a buffer of its own.
class RowBand {
 public:
  RowBand(const ExrScanlineImage& image, int rows) : image_(image), buffers_(image.channels.size()) {
    for (std::size_t c = 0; c < buffers_.size(); ++c) buffers_[c].resize(rowBytes(c) * std::size_t(rows));
  }
  // Fills rows [first_row, first_row + rows) and returns OpenEXR's view of them.
  Imf::FrameBuffer fill(int first_row, int rows) {
    tbb::parallel_for(0, rows, [&](int r) {
      for (std::size_t c = 0; c < buffers_.size(); ++c) {
        image_.channels[c].fill(first_row + r, buffers_[c].data() + rowBytes(c) * std::size_t(r));
      }
    });
    Imf::FrameBuffer slices;
    for (std::size_t c = 0; c < buffers_.size(); ++c) {
      const ExrChannel& channel = image_.channels[c];
      const std::size_t sample = bytesPerSample(channel.type);
      slices.insert(channel.name, Imf::Slice::Make(toImf(channel.type), buffers_[c].data(), Imath::V2i(0, first_row),
                                                   image_.width, rows, sample, rowBytes(c)));
    }
    return slices;
  }

 private:
  std::size_t rowBytes(std::size_t c) const { return std::size_t(image_.width) * bytesPerSample(image_.channels[c].type); }
  const ExrScanlineImage& image_;
  std::vector<HugePageVector<std::uint8_t>> buffers_;
};

// The channels are computed and written band by band: a band holds whole blocks for every
// thread of OpenEXR's pool (which compresses them in parallel; the file does not depend on
// its size), not the whole image (HD with 20 channels: 166 MB).
void writeThroughImf(const std::string& path, const ExrScanlineImage& image) {
  Imf::Header header(image.width, image.height);  // display window = data window, increasing y
  header.compression() = toImf(image.compression);
  header.zipCompressionLevel() = kImfZipLevel;
  for (const ExrAttribute& attribute : image.attributes) insertImfAttribute(header, attribute);
  for (const ExrChannel& channel : image.channels) header.channels().insert(channel.name, Imf::Channel(toImf(channel.type)));
  const int threads = tbb::this_task_arena::max_concurrency();
  Imf::setGlobalThreadCount(threads);
  const int band_rows = std::min(image.height, std::max(64, 2 * threads * linesPerBlock(image.compression)));
  RowBand band(image, band_rows);
  AtomicFile file(path);
  AtomicExrStream stream(file);
  try {
    Imf::OutputFile exr(stream, header);
    for (int first_row = 0; first_row < image.height; first_row += band_rows) {
      const int rows = std::min(band_rows, image.height - first_row);
      exr.setFrameBuffer(band.fill(first_row, rows));
      exr.writePixels(rows);
    }
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    stream.throwIfFailed();  // OpenEXR's own message about a failed write is less precise
    throw ImageFileError(path + ": " + e.what());
  }
  stream.throwIfFailed();
  file.commit();
}

}  // namespace

void writeExrFile(const std::string& path, const ExrScanlineImage& image) {
  switch (image.compression) {
    case ExrCompression::kNone:
    case ExrCompression::kZips:
    case ExrCompression::kZip: writeThroughCore(path, image); break;
    default: writeThroughImf(path, image);
  }
}

}  // namespace ffraster
