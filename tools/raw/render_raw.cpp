// Raw render: a scene file in, its pixels out as raw bytes, with no image library (only the
// core: raster/ and scene/), so that it builds for any CPU and two CPUs' renders compare
// with cmp. .ci/steps/40-arm64.sh runs it natively and under qemu-aarch64.
//
// Contract: `ffraster_render_raw SCENE.json COLOR.rgba [DEPTH.u32] [--threads N]` renders
// SCENE as `ffraster render` does (renderScene, scene/render.h) and writes to COLOR the
// framebuffer's colour: width x height x 4 bytes, RGBA8, top row first, the pixels
// `ffraster render` writes to its PNG. DEPTH, if given, receives the 24-bit depth values,
// width x height little-endian uint32. One line on stdout gives the image size and what the
// CPU offers (the SIMD features the kernels may use). Exit status as the tool's
// (apps/command_line.h): 2 for bad arguments or a scene that cannot be read or is not
// valid (the message names the file and JSON path; nothing is written), 3 when an output
// cannot be written or closed (then neither output is left), 1 for anything else.
// Built with the image library (not FFRASTER_CORE_ONLY), `ffraster_render_raw --image
// IMAGE.png COLOR.rgba` instead writes the pixels of an image file, as io/image_file.h
// reads them (RGBA8, top row first), so a golden image compares with a render by cmp.
#include <scene/render.h>
#include <scene/scene_file.h>

#if defined(__aarch64__)
#include <sys/auxv.h>
#include <sys/prctl.h>
#endif
#if FFRASTER_RAW_HAVE_IO
#include <io/image_file.h>
#endif
#if FFRASTER_RAW_HAVE_HWY
#include <hwy/targets.h>
#endif

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr int kExitFailure = 1, kExitBadInput = 2, kExitIoFailure = 3;  // apps/command_line.h

struct BadArguments : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct WriteFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Arguments {
  std::string scene_path, color_path, depth_path;
  std::string image_path;  // --image: decode this image instead of rendering
  int threads = 0;
};

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--threads") {
      if (i + 1 == argc) throw BadArguments("--threads needs a value");
      const std::string value = argv[++i];
      std::size_t used = 0;
      try {
        args.threads = std::stoi(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != value.size() || args.threads < 0 || args.threads > 1024) {
        throw BadArguments("--threads: " + value + " is not an integer in [0, 1024]");
      }
    } else if (arg == "--image" && FFRASTER_RAW_HAVE_IO) {
      if (i + 1 == argc) throw BadArguments("--image needs a file");
      args.image_path = argv[++i];
    } else {
      positional.push_back(arg);
    }
  }
  if (!args.image_path.empty()) {
    if (positional.size() != 1) throw BadArguments("usage: ffraster_render_raw --image IMAGE COLOR.rgba");
    args.color_path = positional[0];
    return args;
  }
  if (positional.size() < 2 || positional.size() > 3) {
    throw BadArguments("usage: ffraster_render_raw SCENE.json COLOR.rgba [DEPTH.u32] [--threads N]");
  }
  args.scene_path = positional[0];
  args.color_path = positional[1];
  if (positional.size() == 3) args.depth_path = positional[2];
  return args;
}

// Writes `size` bytes to `path`, checking the write and the close; removes a partial file.
void writeBytes(const std::string& path, const void* data, std::size_t size) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) throw WriteFailure(path + ": cannot open for writing: " + std::strerror(errno));
  const bool written = std::fwrite(data, 1, size, file) == size;
  const int saved_errno = errno;
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::remove(path.c_str());
    throw WriteFailure(path + ": cannot write: " + std::strerror(written ? errno : saved_errno));
  }
}

// The CPU's SIMD features that the kernels may dispatch on, and Highway's pick when built with it.
std::string cpuFeatures() {
  std::string features;
#if defined(__aarch64__)
  const unsigned long hwcap = getauxval(AT_HWCAP), hwcap2 = getauxval(AT_HWCAP2);
  features = "aarch64";
  if (hwcap & HWCAP_ASIMD) features += " neon";
  if (hwcap & HWCAP_SVE) {
    features += " sve (" + std::to_string((prctl(PR_SVE_GET_VL) & PR_SVE_VL_LEN_MASK) * 8) + "-bit)";
  }
  if (hwcap2 & HWCAP2_SVE2) features += " sve2";
#elif defined(__x86_64__)
  features = "x86-64";
  if (__builtin_cpu_supports("fma")) features += " fma";
  if (__builtin_cpu_supports("avx2")) features += " avx2";
  if (__builtin_cpu_supports("avx512f")) features += " avx512f";
#else
  features = "unknown cpu";
#endif
#if FFRASTER_RAW_HAVE_HWY
  const std::int64_t targets = hwy::SupportedTargets() & HWY_TARGETS;
  features += std::string("; highway best target ") + hwy::TargetName(targets & -targets);
#endif
  return features;
}

#if FFRASTER_RAW_HAVE_IO
int decodeImage(const Arguments& args) {
  const ffraster::Rgba8Image image = ffraster::readImage(args.image_path);
  writeBytes(args.color_path, image.pixels.data(), image.pixels.size());
  std::cout << args.image_path << ": " << image.width << "x" << image.height << "\n";
  return 0;
}
#endif

int run(const Arguments& args) {
#if FFRASTER_RAW_HAVE_IO
  if (!args.image_path.empty()) return decodeImage(args);
#endif
  const ffraster::Scene scene = ffraster::loadSceneFile(args.scene_path);
  ffraster::RenderOptions options;
  options.threads = args.threads;
  const ffraster::Framebuffer framebuffer = ffraster::renderScene(scene, options);
  const ffraster::Plane<std::uint8_t>& color = framebuffer.color();
  writeBytes(args.color_path, color.data(), color.size());
  if (!args.depth_path.empty()) {
    static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the depth file is little-endian");
    const ffraster::Plane<std::uint32_t>& depth = framebuffer.depth();
    try {
      writeBytes(args.depth_path, depth.data(), depth.size() * sizeof depth[0]);
    } catch (const WriteFailure&) {
      std::remove(args.color_path.c_str());  // all outputs or none
      throw;
    }
  }
  std::cout << args.scene_path << ": " << framebuffer.width() << "x" << framebuffer.height() << " ("
            << cpuFeatures() << ")\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const auto fail = [](const std::exception& error, int status) {
    std::cerr << "ffraster_render_raw: " << error.what() << "\n";
    return status;
  };
  try {
    return run(parseArguments(argc, argv));
  } catch (const BadArguments& error) {
    return fail(error, kExitBadInput);
  } catch (const ffraster::SceneError& error) {
    return fail(error, kExitBadInput);
  } catch (const WriteFailure& error) {
    return fail(error, kExitIoFailure);
  } catch (const std::exception& error) {
    return fail(error, kExitFailure);
  }
}
