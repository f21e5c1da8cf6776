// AOV files through the OpenEXR library: see aov_file.h for the contract.
#include <io/aov_file.h>

#include <io/file_writer.h>
#include <io/image_file.h>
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

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <utility>
#include <vector>

namespace ffraster {

namespace {

// One FLOAT channel of the file, top row first.
struct Plane {
  std::string name;
  std::vector<float> values;
};

enum PlaneIndex { kR, kG, kB, kA, kNx, kNy, kNz, kZ, kWindowDepth, kPx, kPy, kPz, kU, kV, kPlaneCount };

const char* const kPlaneNames[kPlaneCount] = {"R",   "G",   "B",   "A",   "N.X", "N.Y",  "N.Z",
                                              "Z",   "depth.window", "P.X", "P.Y", "P.Z", "uv.U", "uv.V"};

std::vector<Plane> emptyPlanes(std::size_t pixels) {
  std::vector<Plane> planes(kPlaneCount);
  for (int k = 0; k < kPlaneCount; ++k) planes[k] = {kPlaneNames[k], std::vector<float>(pixels, 0.0f)};
  return planes;
}

// What turns an eye-space normal into the normal the file stores.
glm::dmat3 normalTransform(const Scene& scene, NormalSpace space) {
  if (space == NormalSpace::kEye) return glm::dmat3(1.0);
  // The view is a rotation and a translation, so its inverse rotation is the transpose.
  return glm::transpose(glm::dmat3(viewMatrix(scene.camera)));
}

void fillPixel(std::vector<Plane>& planes, std::size_t i, const Framebuffer& framebuffer,
               const glm::dmat3& normal_transform, float depth_background) {
  const std::uint8_t* rgba = framebuffer.color().data() + 4 * i;
  for (int c = 0; c < 3; ++c) planes[kR + c].values[i] = float(rgba[c]) / 255.0f;
  planes[kWindowDepth].values[i] = float(double(framebuffer.depth()[i]) / double(kDepthMax));
  const glm::vec3 position = framebuffer.aovs().eye_position[i];
  if (position == glm::vec3(0.0f)) {
    planes[kZ].values[i] = depth_background;
    return;
  }
  const glm::vec3 normal = glm::vec3(normal_transform * glm::dvec3(framebuffer.aovs().eye_normal[i]));
  const glm::vec2 uv = framebuffer.aovs().uv[i];
  const float values[] = {1.0f, normal.x, normal.y, normal.z, -position.z};
  for (int k = 0; k < 5; ++k) planes[kA + k].values[i] = values[k];
  for (int k = 0; k < 3; ++k) planes[kPx + k].values[i] = position[k];
  planes[kU].values[i] = uv.x;
  planes[kV].values[i] = uv.y;
}

std::vector<Plane> buildPlanes(const Scene& scene, const Framebuffer& framebuffer, const AovFileOptions& options) {
  const std::size_t pixels = std::size_t(framebuffer.width()) * framebuffer.height();
  std::vector<Plane> planes = emptyPlanes(pixels);
  const glm::dmat3 normal_transform = normalTransform(scene, options.normal_space);
  for (std::size_t i = 0; i < pixels; ++i) {
    fillPixel(planes, i, framebuffer, normal_transform, options.depth_background);
  }
  return planes;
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
  if (perspective) {
    header.insert("ffraster/fovy", Imf::FloatAttribute(camera.fovy));
  } else {
    const Imath::Box2f window({camera.ortho.x, camera.ortho.z}, {camera.ortho.y, camera.ortho.w});
    header.insert("ffraster/orthoWindow", Imf::Box2fAttribute(window));
  }
  header.insert("ffraster/scene", Imf::StringAttribute(sceneToJson(scene)));
}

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
              std::vector<Plane>& planes, ExrCompression compression, const FileMetadata& metadata) {
  Imf::Header header(width, height);  // display window = data window, increasing y
  header.compression() = toImf(compression);
  addCameraAttributes(header, scene);
  for (const auto& [key, value] : metadata) header.insert(key, Imf::StringAttribute(value));
  Imf::FrameBuffer slices;
  for (Plane& plane : planes) {
    header.channels().insert(plane.name, Imf::Channel(Imf::FLOAT));
    slices.insert(plane.name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(plane.values.data()),
                                         sizeof(float), sizeof(float) * std::size_t(width)));
  }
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
  checkImageOutputPath(path);
}

void writeAovFile(const std::string& path, const Scene& scene, const Framebuffer& framebuffer,
                  const AovFileOptions& options, const FileMetadata& metadata) {
  if (!framebuffer.hasAovs()) throw ImageFileError(path + ": the render has no AOV planes");
  std::vector<Plane> planes = buildPlanes(scene, framebuffer, options);
  writeExr(path, scene, framebuffer.width(), framebuffer.height(), planes, options.compression, metadata);
}

}  // namespace ffraster
