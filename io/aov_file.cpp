// AOV files through the OpenEXR library: see aov_file.h for the contract.
#include <io/aov_file.h>

#include <io/cryptomatte.h>
#include <io/file_writer.h>
#include <io/image_file.h>
#include <raster/huge_pages.h>
#include <scene/scene_file.h>
#include <scene/scene_setup.h>

#include <OpenEXR/ImfBoxAttribute.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <Imath/half.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <utility>
#include <vector>

namespace ffraster {

namespace {

// The channels that are not stored in the framebuffer as the file has them, computed in one
// pass into one interleaved array (the others are read from the framebuffer's planes
// through strides). N is computed even in eye space: the transform by the identity in
// double maps some -0.0 components to +0.0, as the files have always had them.
struct DerivedPixel {
  float r, g, b, a;
  float nx, ny, nz;
  float z, window_depth;
};

// N and uv rounded to HALF, for --aov-type half (OpenEXR writes a slice of the channel's own
// type only).
struct HalfPixel {
  Imath::half nx, ny, nz, u, v;
};

// The Cryptomatte object layer's rank 0 (R: the hashed name, G: coverage) and the empty
// rank 1 (B, A) of one pixel.
struct CryptoPixel {
  float r, g, b, a;
};

// Huge-page backed and reused from frame to frame (raster/huge_pages.h): an HD frame's
// planes are 100 MB, 25 thousand page faults of 4 KiB.
struct ComputedPlanes {
  HugePageVector<DerivedPixel> derived;
  HugePageVector<HalfPixel> halves;  // empty unless AovType::kHalf
  CryptomatteLayer crypto_layer;
  HugePageVector<CryptoPixel> crypto;  // empty unless the CryptoObject channels are written
};

bool wanted(const AovFileOptions& options, const std::string& group) {
  return options.channels.empty() ||
         std::find(options.channels.begin(), options.channels.end(), group) != options.channels.end();
}

// id.object is the index in the scene's objects + 1; 0 (the background) has no ID.
CryptoPixel cryptoPixel(std::uint32_t object_id, const CryptomatteLayer& layer) {
  if (object_id == 0 || object_id > layer.object_ids.size()) return {};
  return {layer.object_ids[object_id - 1], 1.0f, 0.0f, 0.0f};  // no anti-aliasing: coverage 1
}

// What turns an eye-space normal into the normal the file stores.
glm::dmat3 normalTransform(const Scene& scene, NormalSpace space) {
  if (space == NormalSpace::kEye) return glm::dmat3(1.0);
  // The view is a rotation and a translation, so its inverse rotation is the transpose.
  return glm::transpose(glm::dmat3(viewMatrix(scene.camera)));
}

DerivedPixel derivePixel(std::size_t i, const Framebuffer& framebuffer, const glm::dmat3& normal_transform,
                         float depth_background) {
  DerivedPixel pixel{};
  const std::uint8_t* rgba = framebuffer.color().data() + 4 * i;
  pixel.r = float(rgba[0]) / 255.0f;
  pixel.g = float(rgba[1]) / 255.0f;
  pixel.b = float(rgba[2]) / 255.0f;
  pixel.window_depth = float(double(framebuffer.depth()[i]) / double(kDepthMax));
  const glm::vec3 position = framebuffer.aovs().eye_position[i];
  if (position == glm::vec3(0.0f)) {
    pixel.z = depth_background;
    return pixel;
  }
  const glm::vec3 normal = glm::vec3(normal_transform * glm::dvec3(framebuffer.aovs().eye_normal[i]));
  pixel.a = 1.0f;
  pixel.nx = normal.x;
  pixel.ny = normal.y;
  pixel.nz = normal.z;
  pixel.z = -position.z;
  return pixel;
}

HalfPixel halfPixel(const DerivedPixel& derived, const glm::vec2& uv) {
  return {Imath::half(derived.nx), Imath::half(derived.ny), Imath::half(derived.nz), Imath::half(uv.x),
          Imath::half(uv.y)};
}

ComputedPlanes computePlanes(const Scene& scene, const Framebuffer& framebuffer, const AovFileOptions& options) {
  const int width = framebuffer.width();
  const std::size_t pixels = std::size_t(width) * framebuffer.height();
  ComputedPlanes planes;
  planes.derived.resize(pixels);
  if (options.type == AovType::kHalf) planes.halves.resize(pixels);
  if (wanted(options, kCryptoObjectLayer)) {
    std::vector<std::string> names;
    for (const SurfaceObject& object : scene.objects) names.push_back(object.name);
    planes.crypto_layer = cryptoObjectLayer(names);
    planes.crypto.resize(pixels);
  }
  const glm::dmat3 normal_transform = normalTransform(scene, options.normal_space);
  // Resolve any pending clear once, before the rows run in parallel.
  (void)framebuffer.color();
  tbb::parallel_for(0, framebuffer.height(), [&](int y) {
    for (std::size_t i = std::size_t(y) * width, end = i + width; i < end; ++i) {
      planes.derived[i] = derivePixel(i, framebuffer, normal_transform, options.depth_background);
      if (!planes.halves.empty()) planes.halves[i] = halfPixel(planes.derived[i], framebuffer.aovs().uv[i]);
      if (!planes.crypto.empty()) planes.crypto[i] = cryptoPixel(framebuffer.aovs().object_id[i], planes.crypto_layer);
    }
  });
  return planes;
}

// One channel of the file: its name, its type (in the file and in memory), and where the
// value of pixel (0, 0) is, pixels x_stride bytes apart, rows width * x_stride apart.
// Other writers of extra channels (IDs, ...) append to this list.
struct ExrChannel {
  std::string name;
  Imf::PixelType type;
  const void* first;
  std::size_t x_stride;
};

// The channels in the order of docs/aovs.md, grouped as --aov-channels names them.
struct ChannelGroup {
  const char* name;
  std::vector<ExrChannel> channels;
};

// N and uv from the HALF copies when there are any, else as FLOAT.
std::vector<ChannelGroup> channelGroups(const Framebuffer& framebuffer, const ComputedPlanes& planes) {
  const DerivedPixel* d = planes.derived.data();
  const std::size_t ds = sizeof(DerivedPixel), hs = sizeof(HalfPixel);
  const std::size_t v3 = sizeof(glm::vec3), v2 = sizeof(glm::vec2);
  const float* p = &framebuffer.aovs().eye_position.data()->x;
  const float* uv = &framebuffer.aovs().uv.data()->x;
  const std::uint32_t* object_id = framebuffer.aovs().object_id.data();
  const std::uint32_t* primitive_id = framebuffer.aovs().primitive_id.data();
  const std::size_t us = sizeof(std::uint32_t);
  const std::string crypto = std::string(kCryptoObjectLayer) + "00.";
  ChannelGroup normal{"N", {{"N.X", Imf::FLOAT, &d->nx, ds}, {"N.Y", Imf::FLOAT, &d->ny, ds}, {"N.Z", Imf::FLOAT, &d->nz, ds}}};
  ChannelGroup surface{"uv", {{"uv.U", Imf::FLOAT, uv, v2}, {"uv.V", Imf::FLOAT, uv + 1, v2}}};
  if (!planes.halves.empty()) {
    const HalfPixel* h = planes.halves.data();
    normal.channels = {{"N.X", Imf::HALF, &h->nx, hs}, {"N.Y", Imf::HALF, &h->ny, hs}, {"N.Z", Imf::HALF, &h->nz, hs}};
    surface.channels = {{"uv.U", Imf::HALF, &h->u, hs}, {"uv.V", Imf::HALF, &h->v, hs}};
  }
  std::vector<ChannelGroup> groups = {
      {"R", {{"R", Imf::FLOAT, &d->r, ds}}},
      {"G", {{"G", Imf::FLOAT, &d->g, ds}}},
      {"B", {{"B", Imf::FLOAT, &d->b, ds}}},
      {"A", {{"A", Imf::FLOAT, &d->a, ds}}},
      normal,
      {"Z", {{"Z", Imf::FLOAT, &d->z, ds}}},
      {"depth.window", {{"depth.window", Imf::FLOAT, &d->window_depth, ds}}},
      {"P", {{"P.X", Imf::FLOAT, p, v3}, {"P.Y", Imf::FLOAT, p + 1, v3}, {"P.Z", Imf::FLOAT, p + 2, v3}}},
      surface,
      {"id", {{"id.object", Imf::UINT, object_id, us}, {"id.primitive", Imf::UINT, primitive_id, us}}},
  };
  if (!planes.crypto.empty()) {  // computed only when asked for
    const CryptoPixel* c = planes.crypto.data();
    const std::size_t cs = sizeof(CryptoPixel);
    groups.push_back({kCryptoObjectLayer, {{crypto + "R", Imf::FLOAT, &c->r, cs}, {crypto + "G", Imf::FLOAT, &c->g, cs},
                                           {crypto + "B", Imf::FLOAT, &c->b, cs}, {crypto + "A", Imf::FLOAT, &c->a, cs}}});
  }
  return groups;
}

std::vector<ExrChannel> selectedChannels(const Framebuffer& framebuffer, const ComputedPlanes& planes,
                                         const AovFileOptions& options) {
  std::vector<ExrChannel> selected;
  for (const ChannelGroup& group : channelGroups(framebuffer, planes)) {
    if (!wanted(options, group.name)) continue;
    selected.insert(selected.end(), group.channels.begin(), group.channels.end());
  }
  return selected;
}

// glm is column-major with column vectors; Imath multiplies row vectors (p * M). The
// transpose that converts one into the other leaves the 16 numbers in the same order.
Imath::M44f toImath(const glm::dmat4& m) {
  const glm::mat4 f(m);
  return Imath::M44f(f[0][0], f[0][1], f[0][2], f[0][3], f[1][0], f[1][1], f[1][2], f[1][3],
                     f[2][0], f[2][1], f[2][2], f[2][3], f[3][0], f[3][1], f[3][2], f[3][3]);
}

// OpenEXR's camera space is RenderMan's: left-handed, +z into the picture. GL eye space
// looks down -z, so worldToCamera is the view matrix followed by z -> -z.
glm::dmat4 worldToCamera(const Scene& scene) {
  glm::dmat4 flip_z(1.0);
  flip_z[2][2] = -1.0;
  return flip_z * viewMatrix(scene.camera);
}

// NDC (RenderMan): after the divide by w, (0, 0) is the display window's top-left corner and
// (1, 1) its bottom-right; z keeps GL's window depth in [0, 1].
glm::dmat4 worldToNdc(const Scene& scene) {
  glm::dmat4 clip_to_ndc(1.0);
  clip_to_ndc[0][0] = 0.5;
  clip_to_ndc[1][1] = -0.5;
  clip_to_ndc[2][2] = 0.5;
  clip_to_ndc[3] = glm::dvec4(0.5, 0.5, 0.5, 1.0);
  return clip_to_ndc * projectionMatrix(scene) * viewMatrix(scene.camera);
}

void addCameraAttributes(Imf::Header& header, const Scene& scene) {
  Imf::addWorldToCamera(header, toImath(worldToCamera(scene)));
  Imf::addWorldToNDC(header, toImath(worldToNdc(scene)));
  const Camera& camera = scene.camera;
  header.insert("ffraster/near", Imf::FloatAttribute(camera.near_plane));
  header.insert("ffraster/far", Imf::FloatAttribute(camera.far_plane));
  const bool perspective = camera.projection == Projection::kPerspective;
  header.insert("ffraster/projection", Imf::StringAttribute(perspective ? "perspective" : "orthographic"));
  if (perspective && camera.frustum) {
    const glm::vec4& f = *camera.frustum;
    header.insert("ffraster/frustum", Imf::Box2fAttribute(Imath::Box2f({f.x, f.z}, {f.y, f.w})));
  } else if (perspective) {
    header.insert("ffraster/fovy", Imf::FloatAttribute(camera.fovy));
  } else {
    const Imath::Box2f window({camera.ortho.x, camera.ortho.z}, {camera.ortho.y, camera.ortho.w});
    header.insert("ffraster/orthoWindow", Imf::Box2fAttribute(window));
  }
  header.insert("ffraster/scene", Imf::StringAttribute(sceneToJson(scene)));
}

// zlib's level for ZIP and ZIPS (and DWA's lossless zip stage). Not an attribute: it changes
// how well the blocks deflate, never a value (every channel and attribute compared exactly
// with level 4's files). OpenEXR 3.1's default is 4. An HD frame with every AOV (20
// channels, 166 MB), on one core: level 6 1454 ms, 32.15 MB; 4 1296 ms, 32.23 MB;
// 3 1062 ms, 32.90 MB; 1 1043 ms, 33.17 MB. Level 3 costs 18 % less than 4 for 2 % more bytes.
constexpr int kExrZipLevel = 3;

Imf::Compression toImf(ExrCompression compression) {
  static const Imf::Compression table[] = {
      Imf::NO_COMPRESSION, Imf::RLE_COMPRESSION,   Imf::ZIPS_COMPRESSION, Imf::ZIP_COMPRESSION,
      Imf::PIZ_COMPRESSION, Imf::PXR24_COMPRESSION, Imf::B44_COMPRESSION,  Imf::B44A_COMPRESSION,
      Imf::DWAA_COMPRESSION, Imf::DWAB_COMPRESSION};
  return table[static_cast<int>(compression)];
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

void writeExr(const std::string& path, const Scene& scene, int width, int height,
              const std::vector<ExrChannel>& channels, const FileMetadata& attributes,
              ExrCompression compression, const FileMetadata& metadata) {
  Imf::Header header(width, height);  // display window = data window, increasing y
  header.compression() = toImf(compression);
  header.zipCompressionLevel() = kExrZipLevel;
  addCameraAttributes(header, scene);
  for (const auto& [key, value] : metadata) header.insert(key, Imf::StringAttribute(value));
  for (const auto& [key, value] : attributes) header.insert(key, Imf::StringAttribute(value));
  Imf::FrameBuffer slices;
  for (const ExrChannel& channel : channels) {
    header.channels().insert(channel.name, Imf::Channel(channel.type));
    slices.insert(channel.name, Imf::Slice(channel.type, const_cast<char*>(static_cast<const char*>(channel.first)),
                                           channel.x_stride, channel.x_stride * std::size_t(width)));
  }
  // OpenEXR compresses line blocks on its own pool; the file does not depend on its size.
  Imf::setGlobalThreadCount(tbb::this_task_arena::max_concurrency());
  AtomicFile file(path);
  AtomicExrStream stream(file);
  try {
    Imf::OutputFile exr(stream, header);
    exr.setFrameBuffer(slices);
    exr.writePixels(height);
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

const std::vector<std::string>& aovChannelNames() {
  static const std::vector<std::string> names = {"R", "G", "B", "A", "N", "Z", "depth.window", "P", "uv",
                                                 "id", kCryptoObjectLayer};
  return names;
}

const std::map<std::string, ExrCompression>& exrCompressionNames() {
  static const std::map<std::string, ExrCompression> names = {
      {"none", ExrCompression::kNone}, {"rle", ExrCompression::kRle},     {"zips", ExrCompression::kZips},
      {"zip", ExrCompression::kZip},   {"piz", ExrCompression::kPiz},     {"pxr24", ExrCompression::kPxr24},
      {"b44", ExrCompression::kB44},   {"b44a", ExrCompression::kB44a},   {"dwaa", ExrCompression::kDwaa},
      {"dwab", ExrCompression::kDwab}};
  return names;
}

void checkAovOutputPath(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (extension != ".exr") throw ImageFileError(path + ": AOV files are OpenEXR; the name must end in .exr");
  checkOutputLocation(path);
}

void writeAovFile(const std::string& path, const Scene& scene, const Framebuffer& framebuffer,
                  const AovFileOptions& options, const FileMetadata& metadata) {
  if (!framebuffer.hasAovs()) throw ImageFileError(path + ": the render has no AOV planes");
  const ComputedPlanes planes = computePlanes(scene, framebuffer, options);
  const std::vector<ExrChannel> channels = selectedChannels(framebuffer, planes, options);
  // The Cryptomatte attributes (name, hash, conversion, manifest) go with its channels.
  FileMetadata crypto_attributes;
  if (wanted(options, kCryptoObjectLayer)) {
    crypto_attributes.assign(planes.crypto_layer.attributes.begin(), planes.crypto_layer.attributes.end());
  }
  writeExr(path, scene, framebuffer.width(), framebuffer.height(), channels, crypto_attributes,
           options.compression, metadata);
}

}  // namespace ffraster
