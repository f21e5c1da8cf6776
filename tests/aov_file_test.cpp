// AOV files (io/aov_file.h) read back through OpenImageIO: channel names and types, unit
// normals, Z against analytic ray intersections, depth.window against the depth buffer, the
// background conventions and the camera attributes.
//
// Geometry tolerance: the smooth torus is drawn as a 512 x 1024 polygon mesh. Its chords sit
// at most r(1 - cos(pi/512)) + R(1 - cos(pi/1024)) ~ 1.5e-5 units inside the true surface,
// and vertices snap to 1/256 pixel (~1e-4 units at this distance, moving the hit along a
// tilted facet by about that times tan(incidence)). At ~3.5 units from the camera both are
// below 1e-5 relative as long as the ray is not grazing, so the pixels compared are those
// where the analytic surface faces the ray (|cos| >= 0.3) and the tolerance is the issue's
// 1e-4 relative. The plane is exact (up to float interpolation), checked at 1e-5.
#include <io/aov_file.h>
#include <io/cryptomatte.h>
#include <scene/render.h>
#include <scene/scene_file.h>
#include <scene/scene_setup.h>

#include <io/srgb_decode.h>

#include <OpenEXR/ImfChromaticitiesAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenImageIO/imageio.h>
#include <Imath/half.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <optional>

namespace ffraster {
namespace {

const std::vector<std::string> kChannels = {"R",   "G",   "B",   "A",   "N.X", "N.Y", "N.Z",
                                            "Z",   "depth.window", "P.X", "P.Y", "P.Z", "uv.U", "uv.V"};

struct ExrImage {
  OIIO::ImageSpec spec;
  std::vector<float> pixels;
  float at(int x, int y, const std::string& channel) const {
    const int c = spec.channelindex(channel);
    return pixels[(std::size_t(y) * spec.width + x) * spec.nchannels + c];
  }
};

ExrImage readExr(const std::string& path) {
  auto input = OIIO::ImageInput::open(path);
  EXPECT_TRUE(input) << OIIO::geterror();
  ExrImage image;
  image.spec = input->spec();
  image.pixels.resize(std::size_t(image.spec.width) * image.spec.height * image.spec.nchannels);
  EXPECT_TRUE(input->read_image(0, 0, 0, image.spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()));
  return image;
}

Scene smoothTorusScene() {
  Scene scene;
  scene.image.width = 160;
  scene.image.height = 120;
  scene.camera.eye = {0.3f, -3.0f, 1.6f};
  scene.objects.front().segments = {512, 1024};
  scene.lights.push_back(SceneLight{});
  scene.lights[0].diffuse = scene.lights[0].specular = {1, 1, 1, 1};
  return scene;
}

std::string writeAovsOf(const Scene& scene, const std::string& name, Framebuffer* framebuffer_out = nullptr,
                        const AovFileOptions& options = {}) {
  RenderOptions render_options;
  render_options.aovs = true;
  const Framebuffer framebuffer = renderScene(scene, render_options);
  const std::string path = (std::filesystem::temp_directory_path() / (std::to_string(getpid()) + "_" + name)).string();
  writeAovFile(path, scene, framebuffer, options);
  if (framebuffer_out) *framebuffer_out = framebuffer;
  return path;
}

// World-space ray through the centre of pixel (px, py), and its eye-space direction.
struct PixelRay {
  glm::dvec3 origin, direction, eye_direction;  // direction: unit; eye_direction: z = -1
};

PixelRay pixelRay(const Scene& scene, int px, int py) {
  const double tan_half = std::tan(glm::radians(double(scene.camera.fovy)) / 2.0);
  const double aspect = double(scene.image.width) / scene.image.height;
  const double x_ndc = 2.0 * (px + 0.5) / scene.image.width - 1.0;
  const double y_ndc = 1.0 - 2.0 * (py + 0.5) / scene.image.height;
  PixelRay ray;
  ray.eye_direction = {x_ndc * tan_half * aspect, y_ndc * tan_half, -1.0};
  ray.origin = glm::dvec3(scene.camera.eye);
  ray.direction = glm::normalize(glm::transpose(glm::dmat3(viewMatrix(scene.camera))) * ray.eye_direction);
  return ray;
}

double torusDistance(const glm::dvec3& p, double big, double small) {
  return glm::length(glm::dvec2(glm::length(glm::dvec2(p.x, p.y)) - big, p.z)) - small;
}

// Sphere tracing with the torus's exact distance function converges to the first hit.
std::optional<double> rayTorus(const PixelRay& ray, double big, double small) {
  double t = 0.0;
  for (int step = 0; step < 100000 && t < 100.0; ++step) {
    const double d = torusDistance(ray.origin + t * ray.direction, big, small);
    if (d < 1e-12) return t;
    t += d;
  }
  return std::nullopt;
}

glm::dvec3 torusNormal(const glm::dvec3& p, double big) {
  const glm::dvec3 ring_point = big * glm::normalize(glm::dvec3(p.x, p.y, 0.0));
  return glm::normalize(p - ring_point);
}

TEST(AovFile, ChannelsAreFloatWithTheDocumentedNames) {
  const ExrImage image = readExr(writeAovsOf(smoothTorusScene(), "ffraster_aov_channels.exr"));
  EXPECT_EQ(image.spec.width, 160);
  EXPECT_EQ(image.spec.height, 120);
  const char* const id_channels[] = {"id.object", "id.primitive"};
  const char* const crypto_channels[] = {"CryptoObject00.R", "CryptoObject00.G", "CryptoObject00.B", "CryptoObject00.A"};
  EXPECT_EQ(image.spec.nchannels, int(kChannels.size()) + 2 + 4);
  for (const std::string& name : kChannels) {
    const int index = image.spec.channelindex(name);
    ASSERT_GE(index, 0) << name;
    EXPECT_EQ(image.spec.channelformat(index), OIIO::TypeDesc::FLOAT) << name;
  }
  for (const std::string name : crypto_channels) {
    ASSERT_GE(image.spec.channelindex(name), 0) << name;
    EXPECT_EQ(image.spec.channelformat(image.spec.channelindex(name)), OIIO::TypeDesc::FLOAT) << name;
  }
  for (const std::string name : id_channels) {
    ASSERT_GE(image.spec.channelindex(name), 0) << name;
    EXPECT_EQ(image.spec.channelformat(image.spec.channelindex(name)), OIIO::TypeDesc::UINT) << name;
  }
  EXPECT_EQ(image.spec.get_string_attribute("cryptomatte/3ae39a5/name"), "CryptoObject");
  EXPECT_EQ(image.spec.get_string_attribute("cryptomatte/3ae39a5/manifest"),
            "{\"object0\":\"" + cryptomatteHexId("object0") + "\"}");
  EXPECT_EQ(image.spec.get_string_attribute("compression"), "zip");
  EXPECT_EQ(image.spec.x, 0);
  EXPECT_EQ(image.spec.full_width, 160);
}

TEST(AovFile, ChosenChannelsOnlyAndHalfForNormalsAndUvOnly) {
  AovFileOptions options;
  options.channels = {"N", "Z", "uv", "P"};
  options.type = AovType::kHalf;
  Framebuffer framebuffer(1, 1);
  const ExrImage half = readExr(writeAovsOf(smoothTorusScene(), "ffraster_aov_half.exr", &framebuffer, options));
  options.type = AovType::kFloat;
  const ExrImage full = readExr(writeAovsOf(smoothTorusScene(), "ffraster_aov_float.exr", nullptr, options));
  EXPECT_EQ(half.spec.nchannels, 9);
  EXPECT_EQ(full.spec.nchannels, 9);
  for (const char* name : {"N.X", "N.Y", "N.Z", "uv.U", "uv.V"}) {
    EXPECT_EQ(half.spec.channelformat(half.spec.channelindex(name)), OIIO::TypeDesc::HALF) << name;
    EXPECT_EQ(full.spec.channelformat(full.spec.channelindex(name)), OIIO::TypeDesc::FLOAT) << name;
  }
  for (const char* name : {"Z", "P.X", "P.Y", "P.Z"}) {
    EXPECT_EQ(half.spec.channelformat(half.spec.channelindex(name)), OIIO::TypeDesc::FLOAT) << name;
  }
  EXPECT_LT(half.spec.channelindex("R"), 0);
  EXPECT_LT(half.spec.channelindex("depth.window"), 0);
  // HALF is the FLOAT value rounded; the FLOAT channels are untouched.
  int compared = 0;
  for (int y = 0; y < half.spec.height; y += 7) {
    for (int x = 0; x < half.spec.width; x += 5) {
      for (const char* name : {"N.Y", "uv.U"}) {
        EXPECT_EQ(half.at(x, y, name), float(Imath::half(full.at(x, y, name)))) << name << " " << x << "," << y;
      }
      EXPECT_EQ(half.at(x, y, "Z"), full.at(x, y, "Z"));
      EXPECT_EQ(half.at(x, y, "P.X"), framebuffer.aovs().eye_position[std::size_t(y) * half.spec.width + x].x);
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(AovFile, NormalsAreUnitWhereCoveredAndZeroOnTheBackground) {
  const ExrImage image = readExr(writeAovsOf(smoothTorusScene(), "ffraster_aov_normals.exr"));
  int covered = 0, background = 0;
  for (int y = 0; y < image.spec.height; ++y) {
    for (int x = 0; x < image.spec.width; ++x) {
      const glm::dvec3 n(image.at(x, y, "N.X"), image.at(x, y, "N.Y"), image.at(x, y, "N.Z"));
      if (image.at(x, y, "A") > 0.0f) {
        ++covered;
        EXPECT_NEAR(glm::length(n), 1.0, 1e-5) << x << "," << y;
        continue;
      }
      ++background;
      EXPECT_EQ(n, glm::dvec3(0.0));
      EXPECT_EQ(image.at(x, y, "Z"), std::numeric_limits<float>::infinity());
      EXPECT_EQ(image.at(x, y, "depth.window"), 1.0f);
      EXPECT_EQ(image.at(x, y, "P.Z"), 0.0f);
    }
  }
  EXPECT_GT(covered, 2000);
  EXPECT_GT(background, 2000);
}

TEST(AovFile, ZMatchesTheAnalyticRayTorusIntersection) {
  const Scene scene = smoothTorusScene();
  const ExrImage image = readExr(writeAovsOf(scene, "ffraster_aov_torus_z.exr"));
  int compared = 0;
  for (int y = 2; y < scene.image.height; y += 5) {
    for (int x = 2; x < scene.image.width; x += 5) {
      const PixelRay ray = pixelRay(scene, x, y);
      const std::optional<double> t = rayTorus(ray, 1.0, 0.4);
      if (!t || image.at(x, y, "A") == 0.0f) continue;
      const glm::dvec3 hit = ray.origin + *t * ray.direction;
      if (std::abs(glm::dot(torusNormal(hit, 1.0), ray.direction)) < 0.3) continue;
      const double expected_z = *t / glm::length(ray.eye_direction);  // eye direction has z = -1
      EXPECT_NEAR(image.at(x, y, "Z") / expected_z, 1.0, 1e-4) << x << "," << y;
      EXPECT_FLOAT_EQ(image.at(x, y, "Z"), -image.at(x, y, "P.Z"));
      ++compared;
    }
  }
  EXPECT_GT(compared, 150);
}

TEST(AovFile, ZMatchesTheAnalyticRayPlaneIntersection) {
  Scene scene = smoothTorusScene();
  scene.objects.front().shape = Shape::kPlane;
  scene.objects.front().segments = {8, 8};
  scene.camera.center = {0.5f, 0.5f, 0.0f};
  scene.camera.eye = {0.6f, -0.3f, 1.2f};
  const ExrImage image = readExr(writeAovsOf(scene, "ffraster_aov_plane_z.exr"));
  int compared = 0;
  for (int y = 0; y < scene.image.height; y += 3) {
    for (int x = 0; x < scene.image.width; x += 3) {
      if (image.at(x, y, "A") == 0.0f) continue;
      const PixelRay ray = pixelRay(scene, x, y);
      const double t = -ray.origin.z / ray.direction.z;
      EXPECT_NEAR(image.at(x, y, "Z") / (t / glm::length(ray.eye_direction)), 1.0, 1e-5) << x << "," << y;
      ++compared;
    }
  }
  EXPECT_GT(compared, 500);
}

TEST(AovFile, DepthWindowAndBeautyEqualTheFramebuffer) {
  Framebuffer framebuffer(1, 1);
  const ExrImage image = readExr(writeAovsOf(smoothTorusScene(), "ffraster_aov_depth.exr", &framebuffer));
  for (int y = 0; y < image.spec.height; ++y) {
    for (int x = 0; x < image.spec.width; ++x) {
      const std::size_t i = std::size_t(y) * image.spec.width + x;
      ASSERT_EQ(image.at(x, y, "depth.window"), float(double(framebuffer.depth()[i]) / double(kDepthMax)));
      ASSERT_EQ(image.at(x, y, "R"), srgbDecodeFloat()[framebuffer.color()[4 * i]]);
      ASSERT_EQ(image.at(x, y, "B"), srgbDecodeFloat()[framebuffer.color()[4 * i + 2]]);
    }
  }
}

// Read with OpenEXR itself, as a compositor would: the tags, and R of the background pixel
// (a clear colour's red 0.05 is byte 13, decoded 0.0040238..., float 0x3b83e1c6).
TEST(AovFile, BeautyIsSceneLinearRec709AndSaysSo) {
  Framebuffer framebuffer(1, 1);
  Scene scene = smoothTorusScene();
  scene.image.clear_color = {0.05f, 0.05f, 0.08f, 1.0f};
  const std::string path = writeAovsOf(scene, "ffraster_aov_linear.exr", &framebuffer);
  Imf::InputFile file(path.c_str());
  const Imf::Header& header = file.header();
  EXPECT_EQ(header.typedAttribute<Imf::StringAttribute>("oiio:ColorSpace").value(), "lin_rec709");
  const Imf::Chromaticities chromaticities = header.typedAttribute<Imf::ChromaticitiesAttribute>("chromaticities").value();
  EXPECT_EQ(chromaticities.red, Imath::V2f(0.64f, 0.33f));
  EXPECT_EQ(chromaticities.green, Imath::V2f(0.30f, 0.60f));
  EXPECT_EQ(chromaticities.blue, Imath::V2f(0.15f, 0.06f));
  EXPECT_EQ(chromaticities.white, Imath::V2f(0.3127f, 0.3290f));
  std::vector<float> red(std::size_t(framebuffer.width()) * framebuffer.height());
  Imf::FrameBuffer slices;
  slices.insert("R", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(red.data()), 4, 4 * std::size_t(framebuffer.width())));
  file.setFrameBuffer(slices);
  file.readPixels(header.dataWindow().min.y, header.dataWindow().max.y);
  ASSERT_EQ(framebuffer.color()[0], 13);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &red[0], 4);
  EXPECT_EQ(bits, 0x3b83e1c6u);
  std::filesystem::remove(path);
}

TEST(AovFile, DisplayBeautyIsTheBytesOver255TaggedSrgb) {
  Framebuffer framebuffer(1, 1);
  AovFileOptions options;
  options.beauty = ExrBeauty::kDisplay;
  const std::string path = writeAovsOf(smoothTorusScene(), "ffraster_aov_display.exr", &framebuffer, options);
  const ExrImage image = readExr(path);
  EXPECT_EQ(image.spec.get_string_attribute("oiio:ColorSpace"), "sRGB");
  EXPECT_FALSE(image.spec.find_attribute("chromaticities"));
  for (std::size_t i = 0; i < framebuffer.color().size() / 4; ++i) {
    const int x = int(i % std::size_t(image.spec.width)), y = int(i / std::size_t(image.spec.width));
    ASSERT_EQ(image.at(x, y, "G"), framebuffer.color()[4 * i + 1] / 255.0f);
  }
  std::filesystem::remove(path);
}

TEST(AovFile, WorldNormalsFollowTheSurfaceAndDepthBackgroundIsConfigurable) {
  const Scene scene = smoothTorusScene();
  AovFileOptions options;
  options.normal_space = NormalSpace::kWorld;
  options.depth_background = 1e10f;
  options.compression = ExrCompression::kPiz;
  const ExrImage image = readExr(writeAovsOf(scene, "ffraster_aov_world.exr", nullptr, options));
  EXPECT_EQ(image.spec.get_string_attribute("compression"), "piz");
  EXPECT_EQ(image.at(0, 0, "Z"), 1e10f);
  int compared = 0;
  for (int y = 1; y < scene.image.height; y += 7) {
    for (int x = 1; x < scene.image.width; x += 7) {
      const PixelRay ray = pixelRay(scene, x, y);
      const std::optional<double> t = rayTorus(ray, 1.0, 0.4);
      if (!t || image.at(x, y, "A") == 0.0f) continue;
      const glm::dvec3 expected = torusNormal(ray.origin + *t * ray.direction, 1.0);
      if (std::abs(glm::dot(expected, ray.direction)) < 0.3) continue;
      const glm::dvec3 normal(image.at(x, y, "N.X"), image.at(x, y, "N.Y"), image.at(x, y, "N.Z"));
      EXPECT_NEAR(glm::length(normal - expected), 0.0, 1e-3) << x << "," << y;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

glm::dvec4 rowTimesMatrix(const glm::dvec4& p, const float* m) {
  glm::dvec4 result(0.0);
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) result[c] += p[r] * m[4 * r + c];
  }
  return result;
}

TEST(AovFile, CameraAttributesFollowOpenExrConventions) {
  const Scene scene = smoothTorusScene();
  const ExrImage image = readExr(writeAovsOf(scene, "ffraster_aov_attributes.exr"));
  const OIIO::ParamValue* to_camera = image.spec.find_attribute("worldToCamera", OIIO::TypeMatrix44);
  const OIIO::ParamValue* to_ndc = image.spec.find_attribute("worldToNDC", OIIO::TypeMatrix44);
  ASSERT_TRUE(to_camera && to_ndc);
  EXPECT_EQ(image.spec.get_float_attribute("ffraster/near"), scene.camera.near_plane);
  EXPECT_EQ(image.spec.get_float_attribute("ffraster/far"), scene.camera.far_plane);
  EXPECT_EQ(image.spec.get_float_attribute("ffraster/fovy"), scene.camera.fovy);
  EXPECT_EQ(image.spec.get_string_attribute("ffraster/projection"), "perspective");
  EXPECT_EQ(sceneToJson(parseScene(image.spec.get_string_attribute("ffraster/scene"))), sceneToJson(scene));
  const glm::dmat4 eye_to_world = glm::inverse(viewMatrix(scene.camera));
  const float* camera_matrix = static_cast<const float*>(to_camera->data());
  const float* ndc_matrix = static_cast<const float*>(to_ndc->data());
  int compared = 0;
  for (int y = 1; y < scene.image.height; y += 9) {
    for (int x = 1; x < scene.image.width; x += 9) {
      if (image.at(x, y, "A") == 0.0f) continue;
      const glm::dvec4 world =
          eye_to_world * glm::dvec4(image.at(x, y, "P.X"), image.at(x, y, "P.Y"), image.at(x, y, "P.Z"), 1.0);
      // Camera space: left-handed, +z forward, so camera z is the Z channel.
      const glm::dvec4 camera = rowTimesMatrix(world, camera_matrix);
      EXPECT_NEAR(camera.z, image.at(x, y, "Z"), 1e-5);
      EXPECT_NEAR(camera.x, image.at(x, y, "P.X"), 1e-5);
      EXPECT_NEAR(camera.y, image.at(x, y, "P.Y"), 1e-5);
      // NDC: (0, 0) top-left, (1, 1) bottom-right of the display window; the fragment's
      // position is the pixel centre's up to vertex snapping (1/256 pixel).
      const glm::dvec4 ndc = rowTimesMatrix(world, ndc_matrix);
      EXPECT_NEAR(ndc.x / ndc.w * scene.image.width, x + 0.5, 0.02);
      EXPECT_NEAR(ndc.y / ndc.w * scene.image.height, y + 0.5, 0.02);
      ++compared;
    }
  }
  EXPECT_GT(compared, 50);
}

}  // namespace
}  // namespace ffraster
