// `ffraster render` through the real tool: AOV files, turntable sequences, shards, mesh
// export, the memory budget, and bad input (exit status 2, nothing written).
#include <apps/frame_sequence.h>
#include <apps/frame_stamp.h>
#include <io/ply_file.h>
#include <scene/scene_file.h>
#include <scene/surface.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

#include <filesystem>
#include <string>
#include <fstream>
#include <iterator>
#include <set>

namespace ffraster {
namespace {

namespace fs = std::filesystem;

#ifdef FFRASTER_TOOL_PATH
const std::string kTool = FFRASTER_TOOL_PATH;
#else
// The tool lands beside test-output/ in the build directory (apps/CMakeLists.txt).
const std::string kTool = (std::filesystem::path(FFRASTER_TEST_OUTPUT_DIR).parent_path() / "ffraster").string();
#endif

const std::string kSceneJson = R"({"version": 1, "image": {"width": 40, "height": 30},
  "camera": {"eye": [0.5, -3.5, 1.8]}, "object": {"segments": [16, 32]}, "lights": [{"position": [3, -3, 4, 1]}]})";

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A fresh directory holding scene.json.
fs::path freshDirectory(const std::string& name, const std::string& scene_json = kSceneJson) {
  const fs::path directory = fs::temp_directory_path() /
                              ("ffraster_render_cli_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(directory);
  fs::create_directories(directory);
  std::ofstream(directory / "scene.json") << scene_json;
  return directory;
}

struct ToolRun {
  int status = -1;
  std::string error_output;
};

// Runs `SHELL_PREFIX ffraster ARGS` in `directory`, stderr to a file outside it.
ToolRun runTool(const fs::path& directory, const std::string& args, const std::string& shell_prefix = "") {
  const fs::path stderr_path = directory.string() + ".stderr";
  const std::string command = "cd '" + directory.string() + "' && " + shell_prefix + " '" + kTool + "' " + args +
                              " 2> '" + stderr_path.string() + "' > /dev/null";
  const int raw = std::system(command.c_str());
  ToolRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.error_output = readFile(stderr_path);
  return run;
}

// Runs `ffraster render scene.json ARGS` in `directory`.
ToolRun render(const fs::path& directory, const std::string& args) { return runTool(directory, "render scene.json " + args); }

// An image file's pixels as 8-bit values (an empty vector when it cannot be read).
std::vector<unsigned char> pixels(const fs::path& path) {
  auto input = OIIO::ImageInput::open(path.string());
  if (!input) return {};
  std::vector<unsigned char> data(std::size_t(input->spec().image_pixels()) * input->spec().nchannels);
  input->read_image(0, 0, 0, -1, OIIO::TypeDesc::UINT8, data.data());
  return data;
}

std::vector<std::string> filesIn(const fs::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(RenderCommand, WritesAnAovFileOiioCanRead) {
  const fs::path directory = freshDirectory("aovs");
  const ToolRun run = render(directory, "-o beauty.png --aovs aovs.exr --exr-compression dwab --normal-space world");
  ASSERT_EQ(run.status, 0) << run.error_output;
  EXPECT_EQ(run.error_output, "");  // no progress bar when stderr is not a terminal
  auto input = OIIO::ImageInput::open((directory / "aovs.exr").string());
  ASSERT_TRUE(input);
  EXPECT_EQ(input->spec().nchannels, 20);  // 14 geometric, id.object, id.primitive, CryptoObject00.RGBA
  EXPECT_EQ(input->spec().get_string_attribute("compression"), "dwab");
  EXPECT_TRUE(fs::exists(directory / "beauty.png"));
}

// --exr-beauty reaches both EXR writers; linear is the default for both.
TEST(RenderCommand, ExrBeautyTagsTheAovFileAndAnExrBeautyAlike) {
  const fs::path directory = freshDirectory("exr_beauty");
  ASSERT_EQ(render(directory, "-o linear.exr --aovs linear_aovs.exr").status, 0);
  ASSERT_EQ(render(directory, "-o display.exr --aovs display_aovs.exr --exr-beauty display").status, 0);
  for (const auto& [name, space] : std::vector<std::pair<std::string, std::string>>{
           {"linear.exr", "lin_rec709"}, {"linear_aovs.exr", "lin_rec709"},
           {"display.exr", "sRGB"}, {"display_aovs.exr", "sRGB"}}) {
    auto input = OIIO::ImageInput::open((directory / name).string());
    ASSERT_TRUE(input) << name;
    EXPECT_EQ(input->spec().get_string_attribute("oiio:ColorSpace"), space) << name;
    EXPECT_EQ(bool(input->spec().find_attribute("chromaticities")), space == "lin_rec709") << name;
  }
}

TEST(RenderCommand, ShardsTogetherGiveTheLocalSequence) {
  const fs::path local = freshDirectory("local"), sharded = freshDirectory("sharded");
  const std::string sequence = "-o 'out.####.png' --aovs 'aov.%04d.exr' --frames 3-7 --orbit 360";
  ASSERT_EQ(render(local, sequence).status, 0);
  for (const char* shard : {"0/3", "1/3", "2/3"}) {
    ASSERT_EQ(render(sharded, sequence + " --shard " + shard).status, 0) << shard;
  }
  const std::vector<std::string> names = filesIn(local);
  ASSERT_EQ(names, filesIn(sharded));
  EXPECT_EQ(names.size(), 11u);  // 5 PNG + 5 EXR + scene.json
  EXPECT_TRUE(fs::exists(local / "out.0003.png"));
  EXPECT_TRUE(fs::exists(local / "aov.0007.exr"));
  for (const std::string& name : names) EXPECT_TRUE(readFile(local / name) == readFile(sharded / name)) << name;
}

TEST(RenderCommand, OrbitFrameEqualsTheTurnedCameraRenderedAlone) {
  const fs::path directory = freshDirectory("orbit");
  ASSERT_EQ(render(directory, "-o 'f.#.png' --frames 0-3 --orbit 90").status, 0);
  Scene turned = parseScene(kSceneJson);
  turned.camera = orbitCamera(turned.camera, orbitAngleDegrees(FrameRange{0, 3}, 90.0, 2));  // 45 degrees
  const fs::path alone = freshDirectory("orbit_alone", sceneToJson(turned));
  ASSERT_EQ(render(alone, "-o single.png").status, 0);
  EXPECT_TRUE(readFile(directory / "f.2.png") == readFile(alone / "single.png"));
  EXPECT_TRUE(readFile(directory / "f.1.png") != readFile(alone / "single.png"));
}

// --fit is "fit": true: the golden reference/13_engine_fit.json (which says it) against the
// same scene without it, fitted on the command line.
TEST(RenderCommand, FitFlagFramesAsCameraFitDoes) {
  std::string text = readFile(fs::path(FFRASTER_SOURCE_DIR) / "reference" / "13_engine_fit.json");
  const std::size_t fit = text.find(R"(, "fit": true)");
  ASSERT_NE(fit, std::string::npos);
  text.erase(fit, std::string(R"(, "fit": true)").size());
  const fs::path directory = freshDirectory("fit", text);
  const ToolRun run = render(directory, "-o fitted.png --aovs fitted.exr");
  ASSERT_EQ(run.status, 0) << run.error_output;
  EXPECT_NE(run.error_output.find("ffraster: warning: scene.json: the eye"), std::string::npos) << run.error_output;
  const ToolRun fitted = render(directory, "--fit -o fitted.png --aovs fitted.exr");
  ASSERT_EQ(fitted.status, 0) << fitted.error_output;
  EXPECT_EQ(fitted.error_output, "");  // a fitted eye is outside the model
  EXPECT_TRUE(pixels(directory / "fitted.png") == pixels(fs::path(FFRASTER_SOURCE_DIR) / "reference" / "13_engine_fit.png"));
  // The AOV file records the fitted camera: it renders the same image again, without a fit.
  auto aovs = OIIO::ImageInput::open((directory / "fitted.exr").string());
  const Scene recorded = parseScene(aovs->spec().get_string_attribute("ffraster/scene"));
  EXPECT_FALSE(recorded.camera.fit.has_value());
  const fs::path again = freshDirectory("fit_again", sceneToJson(recorded));
  ASSERT_EQ(render(again, "-o again.png").status, 0);
  EXPECT_TRUE(pixels(again / "again.png") == pixels(directory / "fitted.png"));
}

TEST(RenderCommand, WarnsWhenTheEyeIsInsideAnObject) {
  const fs::path directory = freshDirectory("eye_inside", R"({"image": {"width": 16, "height": 12},
    "camera": {"eye": [1, 0, 0.2]}, "object": {"segments": [8, 16]}})");
  const ToolRun run = render(directory, "-o out.png");
  EXPECT_EQ(run.status, 0);
  EXPECT_EQ(run.error_output.rfind("ffraster: warning: scene.json: the eye (1.000000, 0.000000, 0.200000) of frame 0 "
                                   "is inside the bounds of object 'object0'", 0), 0u) << run.error_output;
  EXPECT_TRUE(fs::exists(directory / "out.png"));
  EXPECT_EQ(render(directory, "-o out.png --fit").error_output, "");
}

TEST(RenderCommand, WarnsWhenAScaledObjectsNormalsAreNotNormalized) {
  const std::string objects = R"("objects": [{"name": "big", "segments": [8, 16], "transform": [{"scale": [2, 2, 2]}]},
      {"name": "flat", "segments": [8, 16], "transform": [{"rotate": [30, 0, 0, 1]}, {"scale": [1, 1, 0.5]}]},
      {"name": "turned", "segments": [8, 16], "transform": [{"rotate": [30, 1, 1, 0]}]}])";
  const fs::path directory = freshDirectory("scaled", R"({"image": {"width": 16, "height": 12}, )" + objects + "}");
  const ToolRun run = render(directory, "-o out.png");
  EXPECT_EQ(run.status, 0);
  EXPECT_EQ(run.error_output,
            "ffraster: warning: scene.json: object 'big' is scaled, which makes it lit too bright or too dark; set "
            "\"state\": {\"rescale_normal\": true} (or \"normalize\": true)\n"
            "ffraster: warning: scene.json: object 'flat' is scaled non-uniformly, which lights its normals wrongly; "
            "set \"state\": {\"normalize\": true}\n");
  const fs::path rescaled = freshDirectory("rescaled", R"({"image": {"width": 16, "height": 12},
      "state": {"rescale_normal": true}, )" + objects + "}");
  EXPECT_EQ(render(rescaled, "-o out.png").error_output,
            "ffraster: warning: scene.json: object 'flat' is scaled non-uniformly, which lights its normals wrongly; "
            "set \"state\": {\"normalize\": true}\n");
  const fs::path normalized = freshDirectory("normalized", R"({"image": {"width": 16, "height": 12},
      "state": {"normalize": true}, )" + objects + "}");
  EXPECT_EQ(render(normalized, "-o out.png").error_output, "");
}

TEST(RenderCommand, RefusedFitNamesTheSceneFileAndWritesNothing) {
  const fs::path directory = freshDirectory("fit_refused", R"({"camera": {"frustum": [0.1, 0.3, -0.2, 0.15]},
    "object": {"segments": [8, 16]}})");
  const ToolRun run = render(directory, "-o out.png --fit");
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.error_output, "ffraster: error: scene.json: camera.fit: camera.frustum does not contain the view axis, "
                              "so the sphere cannot be centred in it\n");
  EXPECT_EQ(filesIn(directory), std::vector<std::string>{"scene.json"});
}

TEST(RenderCommand, ExportsTheMeshAsDrawn) {
  const fs::path directory = freshDirectory("mesh");
  ASSERT_EQ(render(directory, "-o beauty.png --export-mesh mesh.ply --max-memory 1GiB").status, 0);
  const Mesh expected = buildMesh(parseScene(kSceneJson).objects.front());
  const Mesh back = readPly((directory / "mesh.ply").string());
  EXPECT_EQ(back.indices, expected.indices);
  EXPECT_EQ(back.vertexCount(), expected.vertexCount());
}

// The exported mesh carries what another renderer needs to draw the same: the vertex
// colours, and the texture coordinates after the texture matrix. Drawn again as a mesh
// (with the texture given to it, identity matrix), it gives the golden's pixels.
TEST(RenderCommand, ExportedColoursAndTextureCoordinatesRedrawTheGolden) {
  const fs::path references = fs::path(FFRASTER_SOURCE_DIR) / "reference";
  for (const std::string golden : {"14_vertex_colors", "17_torus_textured"}) {
    SCOPED_TRACE(golden);
    Scene scene = loadSceneFile((references / (golden + ".json")).string());  // paths made absolute
    const fs::path directory = freshDirectory("export_" + golden, sceneToJson(scene));
    ASSERT_EQ(render(directory, "-o first.png --export-mesh mesh.ply").status, 0);
    SurfaceObject redrawn;
    redrawn.shape = Shape::kMesh;
    redrawn.file = "mesh.ply";
    redrawn.material = scene.objects.front().material;
    redrawn.back_material = scene.objects.front().back_material;
    if (const std::optional<ObjectTexture>& texture = scene.objects.front().texture) {
      redrawn.texture = *texture;
      redrawn.texture->transform.clear();  // the exported coordinates are after the matrix
    }
    scene.objects = {redrawn};
    const fs::path again = freshDirectory("export_again_" + golden, sceneToJson(scene));
    fs::copy_file(directory / "mesh.ply", again / "mesh.ply");
    ASSERT_EQ(render(again, "-o again.png").status, 0);
    EXPECT_TRUE(pixels(again / "again.png") == pixels(references / (golden + ".png")));
  }
}

TEST(RenderCommand, BadInputExitsTwoAndWritesNothing) {
  const char* const cases[] = {
      "-o out.png --frames 1-3",                       // several frames, no pattern
      "-o 'out.####.png' --aovs aovs.exr --frames 1-3",  // AOV path without a pattern
      "-o 'out.####.png' --frames 5-3",
      "-o 'out.####.png' --frames -2",
      "-o 'out.####.png' --frames 1-x",
      "-o 'out.####.png' --frames 1-3 --shard 3/3",
      "-o 'missing_#/out.png' --frames 1-2",           // frame directories do not exist
      "-o out.png --aovs aovs.png",
      "-o out.png --aovs out.png",
      "-o out.png --aovs missing/aovs.exr",
      "-o out.png --exr-compression lzma --aovs a.exr",
      "-o out.png --normal-space object --aovs a.exr",
      "-o out.exr --exr-beauty srgb --aovs a.exr",
      "-o out.png --export-mesh missing/mesh.ply",
      "-o out.png --export-mesh mesh.obj",
      "-o out.png --max-memory 1K",
      "-o out.png --max-memory lots",
  };
  for (const char* args : cases) {
    const fs::path directory = freshDirectory("bad");
    const ToolRun run = render(directory, args);
    EXPECT_EQ(run.status, 2) << args;
    EXPECT_EQ(run.error_output.rfind("ffraster: error: ", 0), 0u) << args << ": " << run.error_output;
    EXPECT_EQ(filesIn(directory), std::vector<std::string>{"scene.json"}) << args;
  }
}

TEST(RenderCommand, MemoryBudgetMessageGivesBothNumbers) {
  const fs::path directory = freshDirectory("budget");
  const ToolRun run = render(directory, "-o out.png --max-memory 2M");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.error_output.find("2097152 bytes"), std::string::npos) << run.error_output;
}

}  // namespace
}  // namespace ffraster

// ---- Sequences, many scenes, resume (apps/frame_pipeline.h, apps/render_plan.h) ----------

namespace ffraster {
namespace {

const std::string kOtherSceneJson = R"({"version": 1, "image": {"width": 36, "height": 28},
  "camera": {"eye": [3.5, 0.5, 2.0]}, "object": {"segments": [12, 24], "bumps": {"height": 0.2}}})";

void expectSameFiles(const fs::path& expected, const fs::path& actual, const std::string& context) {
  const std::vector<std::string> names = filesIn(expected);
  ASSERT_EQ(names, filesIn(actual)) << context;
  for (const std::string& name : names) {
    EXPECT_TRUE(readFile(expected / name) == readFile(actual / name)) << context << ": " << name;
  }
}

// The overlapped pipeline (frame n + 1 drawn while frame n is written, two framebuffers in
// flight) writes the bytes of processes that each render one frame alone, for any thread count.
TEST(RenderSequence, OverlappedSequenceEqualsOneFramePerProcessForAnyThreadCount) {
  const std::string sequence = "-o 'out.####.png' --aovs 'aov.####.exr' --frames 1-5 --orbit 360";
  const fs::path alone = freshDirectory("seq_alone");
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(render(alone, sequence + " --threads 1 --shard " + std::to_string(k) + "/5").status, 0);
  }
  EXPECT_EQ(filesIn(alone).size(), 11u);
  for (const char* threads : {"1", "2", "3"}) {
    const fs::path together = freshDirectory(std::string("seq_threads") + threads);
    const ToolRun run = render(together, sequence + " --threads " + threads);
    ASSERT_EQ(run.status, 0) << run.error_output;
    expectSameFiles(alone, together, std::string("--threads ") + threads);
  }
}

// A scheduler's contiguous chunks (--frames A-B of the whole turn, --orbit-range) give the
// frames of the whole sequence rendered at once.
TEST(RenderSequence, ChunksOfTheOrbitRangeEqualTheWholeSequence) {
  const fs::path whole = freshDirectory("chunks_whole"), chunked = freshDirectory("chunks");
  ASSERT_EQ(render(whole, "-o 'out.####.png' --frames 1-7 --orbit 360").status, 0);
  for (const char* chunk : {"1-3", "4-6", "7-7"}) {
    const ToolRun run = render(chunked, std::string("-o 'out.####.png' --orbit 360 --orbit-range 1-7 --frames ") + chunk);
    ASSERT_EQ(run.status, 0) << chunk << ": " << run.error_output;
  }
  expectSameFiles(whole, chunked, "chunks 1-3, 4-6, 7-7 of 1-7");
}

TEST(RenderSequence, EveryFileRecordsTheStampOfItsFrame) {
  const fs::path directory = freshDirectory("stamps");
  ASSERT_EQ(render(directory, "-o 'out.#.png' --aovs 'aov.#.exr' --frames 0-1 --orbit 90").status, 0);
  Scene frame1 = parseScene(kSceneJson);
  frame1.camera = orbitCamera(frame1.camera, 45.0);
  EXPECT_TRUE(fileHasStamp((directory / "out.1.png").string(), beautyStamp(frame1)));
  EXPECT_TRUE(fileHasStamp((directory / "aov.1.exr").string(), aovStamp(frame1, AovFileOptions{})));
  EXPECT_FALSE(fileHasStamp((directory / "out.0.png").string(), beautyStamp(frame1)));
  AovFileOptions world;
  world.normal_space = NormalSpace::kWorld;
  EXPECT_NE(aovStamp(frame1, world), aovStamp(frame1, AovFileOptions{}));
  // The EXR beauty mode changes an EXR's values, so its stamp; a PNG has no such mode.
  AovFileOptions display_aovs;
  display_aovs.beauty = ExrBeauty::kDisplay;
  EXPECT_NE(aovStamp(frame1, display_aovs), aovStamp(frame1, AovFileOptions{}));
  ImageWriteOptions display_image;
  display_image.exr_beauty = ExrBeauty::kDisplay;
  EXPECT_NE(beautyStamp(frame1, "b.exr", display_image), beautyStamp(frame1, "b.exr"));
  EXPECT_NE(beautyStamp(frame1, "b.exr"), beautyStamp(frame1));
  EXPECT_EQ(beautyStamp(frame1, "b.png", display_image), beautyStamp(frame1));
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");  // FIPS 180-2
}

TEST(RenderSequence, ManyScenesInOneProcessEqualEachRenderedAlone) {
  const fs::path directory = freshDirectory("many");
  std::ofstream(directory / "other.json") << kOtherSceneJson;
  fs::create_directories(directory / "out");
  const ToolRun run = runTool(directory, "render scene.json other.json -o 'out/{name}.####.png' "
                                         "--aovs 'out/{name}_aovs.####.exr' --frames 1-2 --orbit 30 --export-mesh 'out/{name}.ply'");
  ASSERT_EQ(run.status, 0) << run.error_output;
  EXPECT_EQ(filesIn(directory / "out").size(), 10u);  // 2 scenes x (2 PNG + 2 EXR + 1 PLY)
  for (const char* name : {"scene", "other"}) {
    const fs::path alone = freshDirectory(std::string("many_alone_") + name);
    fs::copy_file(directory / (std::string(name) + ".json"), alone / "this.json", fs::copy_options::overwrite_existing);
    ASSERT_EQ(runTool(alone, "render this.json -o 'b.####.png' --aovs 'a.####.exr' --frames 1-2 --orbit 30").status, 0);
    for (const char* frame : {"0001", "0002"}) {
      EXPECT_TRUE(readFile(alone / ("b." + std::string(frame) + ".png")) ==
                  readFile(directory / "out" / (std::string(name) + "." + frame + ".png"))) << name << frame;
      EXPECT_TRUE(readFile(alone / ("a." + std::string(frame) + ".exr")) ==
                  readFile(directory / "out" / (std::string(name) + "_aovs." + frame + ".exr"))) << name << frame;
    }
  }
  EXPECT_TRUE(readFile(directory / "out" / "scene.0001.png") != readFile(directory / "out" / "other.0001.png"));
}

// Every scene is checked before the first is drawn: one bad scene or path writes nothing.
TEST(RenderSequence, ManyScenesBadInputExitsTwoAndWritesNothing) {
  const char* const cases[] = {
      "render scene.json missing.json -o 'out/{name}.png'",
      "render scene.json broken.json -o 'out/{name}.png'",
      "render scene.json other.json -o 'out/fixed.png'",                     // no {name}: they would overwrite
      "render scene.json other.json -o 'out/{name}.png' --aovs out/a.exr",   // same for the AOVs
      "render scene.json other.json -o 'out/{name}.png' --export-mesh out/m.ply",
      "render scene.json sub/scene.json -o 'out/{name}.png'",                // two stems alike
      "render scene.json other.json -o 'missing/{name}.png'",
      "render scene.json -o 'out/{name}.tif' --skip-existing",               // no stamp in TIFF
      "render scene.json -o 'out/{name}.png' --aovs 'out/{name}.png'",
      "render scene.json -o 'out/{name}.#.png' --frames 3-9 --orbit-range 4-24",  // chunk outside the turn
      "render scene.json -o 'out/{name}.#.png' --frames 3-9 --orbit-range 4",
  };
  for (const char* args : cases) {
    const fs::path directory = freshDirectory("many_bad");
    std::ofstream(directory / "other.json") << kOtherSceneJson;
    std::ofstream(directory / "broken.json") << R"({"version": 1, "image": {"width": -4}})";
    fs::create_directories(directory / "sub");
    std::ofstream(directory / "sub" / "scene.json") << kOtherSceneJson;
    fs::create_directories(directory / "out");
    const ToolRun run = runTool(directory, args);
    EXPECT_EQ(run.status, 2) << args;
    EXPECT_EQ(run.error_output.rfind("ffraster: error: ", 0), 0u) << args << ": " << run.error_output;
    EXPECT_TRUE(filesIn(directory / "out").empty()) << args;
  }
}

fs::file_time_type anHourAgo() { return fs::file_time_type::clock::now() - std::chrono::hours(1); }

// --skip-existing re-renders a missing file, a truncated one and one made from another scene,
// and leaves every file that is up to date untouched (its mtime, set an hour back, stays).
TEST(RenderSequence, SkipExistingRendersOnlyMissingDamagedAndStaleFiles) {
  const std::string sequence = "-o 'out.####.png' --aovs 'aov.####.exr' --frames 1-4 --orbit 360";
  const fs::path expected = freshDirectory("resume_expected"), directory = freshDirectory("resume");
  ASSERT_EQ(render(expected, sequence).status, 0);
  ASSERT_EQ(render(directory, sequence).status, 0);
  const fs::file_time_type old_time = anHourAgo();
  for (const std::string& name : filesIn(directory)) fs::last_write_time(directory / name, old_time);

  fs::remove(directory / "out.0002.png");                                          // missing
  const std::string exr = readFile(directory / "aov.0003.exr");                    // damaged
  std::ofstream(directory / "aov.0003.exr", std::ios::binary | std::ios::trunc) << exr.substr(0, exr.size() / 2);
  const fs::path other = freshDirectory("resume_other", kOtherSceneJson);          // another scene
  ASSERT_EQ(render(other, sequence).status, 0);
  fs::copy_file(other / "out.0004.png", directory / "out.0004.png", fs::copy_options::overwrite_existing);
  fs::last_write_time(directory / "out.0004.png", old_time);
  fs::last_write_time(directory / "aov.0003.exr", old_time);

  const ToolRun run = render(directory, sequence + " --skip-existing");
  ASSERT_EQ(run.status, 0) << run.error_output;
  expectSameFiles(expected, directory, "after the resume");
  const std::set<std::string> rewritten{"out.0002.png", "aov.0003.exr", "out.0004.png"};
  for (const std::string& name : filesIn(directory)) {
    if (name == "scene.json") continue;
    if (rewritten.count(name)) {
      EXPECT_NE(fs::last_write_time(directory / name), old_time) << name << " was not re-rendered";
    } else {
      EXPECT_EQ(fs::last_write_time(directory / name), old_time) << name << " was rewritten";
    }
  }
  // Same run again: nothing to do, nothing written.
  for (const std::string& name : filesIn(directory)) fs::last_write_time(directory / name, old_time);
  ASSERT_EQ(render(directory, sequence + " --skip-existing").status, 0);
  for (const std::string& name : filesIn(directory)) EXPECT_EQ(fs::last_write_time(directory / name), old_time) << name;
  // Other AOV settings: the AOV files are stale, the beauty images are not.
  ASSERT_EQ(render(directory, sequence + " --skip-existing --normal-space world").status, 0);
  EXPECT_EQ(fs::last_write_time(directory / "out.0001.png"), old_time);
  EXPECT_NE(fs::last_write_time(directory / "aov.0001.exr"), old_time);
}

// A write that fails while the sequence runs (the file-size limit, SIGXFSZ ignored) is an I/O
// failure: exit status 3, not 2, and the frames before it stay.
TEST(RenderSequence, WriteFailureExitsThree) {
  const fs::path directory = freshDirectory("io_failure");
  const ToolRun run = runTool(directory, "render scene.json -o 'out.#.png' --aovs 'aov.#.exr' --frames 1-3 "
                                         "--exr-compression none", "trap '' XFSZ; ulimit -f 32;");
  EXPECT_EQ(run.status, 3) << run.error_output;
  EXPECT_NE(run.error_output.find("aov.1.exr"), std::string::npos) << run.error_output;
}

}  // namespace
}  // namespace ffraster
