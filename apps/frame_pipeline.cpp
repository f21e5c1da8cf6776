// Frame pipeline: see frame_pipeline.h for the contract.
#include <apps/frame_pipeline.h>

#include <apps/frame_stamp.h>
#include <io/image_file.h>
#include <io/ply_file.h>
#include <scene/render.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

namespace ffraster {

namespace {

struct DrawnFrame {
  const FramePlan* plan;
  Scene scene;  // with the frame's camera, for the AOV file's attributes and the stamps
  Framebuffer framebuffer;
};

// The hand-over between the drawing thread and the writer: a slot is reserved before a
// frame is drawn and released once it is written, so at most `capacity` frames exist.
class FrameHandOver {
 public:
  explicit FrameHandOver(int capacity) : capacity_(capacity) { spares_.reserve(std::size_t(capacity)); }

  // Waits for a free slot; false once the writer has given up.
  bool reserve() {
    std::unique_lock<std::mutex> lock(mutex_);
    room_.wait(lock, [&] { return aborted_ || in_flight_ < capacity_; });
    if (aborted_) return false;
    ++in_flight_;
    return true;
  }
  void push(DrawnFrame frame) {
    std::lock_guard<std::mutex> lock(mutex_);
    ready_.push_back(std::move(frame));
    arrived_.notify_one();
  }
  // Waits for the next frame; nullopt when the drawer has finished (or stopped) and all is taken.
  std::optional<DrawnFrame> take() {
    std::unique_lock<std::mutex> lock(mutex_);
    arrived_.wait(lock, [&] { return closed_ || !ready_.empty(); });
    if (ready_.empty()) return std::nullopt;
    DrawnFrame frame = std::move(ready_.front());
    ready_.pop_front();
    return frame;
  }
  // The frame's files are in place; its framebuffer is kept for a later frame to draw into.
  void written(Framebuffer framebuffer) {
    std::lock_guard<std::mutex> lock(mutex_);
    spares_.push_back(std::move(framebuffer));
    --in_flight_;
    room_.notify_one();
  }
  // A framebuffer a written frame left, if any.
  std::optional<Framebuffer> takeSpare() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (spares_.empty()) return std::nullopt;
    Framebuffer framebuffer = std::move(spares_.back());
    spares_.pop_back();
    return framebuffer;
  }
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    arrived_.notify_all();
  }
  void abort() {
    std::lock_guard<std::mutex> lock(mutex_);
    aborted_ = true;
    ready_.clear();
    spares_.clear();
    room_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable room_, arrived_;
  std::deque<DrawnFrame> ready_;
  std::vector<Framebuffer> spares_;  // at most `capacity`: one per frame in flight
  int capacity_;
  int in_flight_ = 0;
  bool closed_ = false;
  bool aborted_ = false;
};

void writeFrame(const DrawnFrame& frame, const FramePipelineOptions& options) {
  const AovFileOptions& aov_options = options.aov_options;
  const FramePlan& plan = *frame.plan;
  if (plan.write_beauty) {
    writeImage(plan.beauty_path, frame.framebuffer, options.image_options, {{kSceneHashKey, beautyStamp(frame.scene, plan.beauty_path, options.image_options)}});
  }
  if (plan.write_aovs) {
    writeAovFile(plan.aov_path, frame.scene, frame.framebuffer, aov_options,
                 {{kSceneHashKey, aovStamp(frame.scene, aov_options)}});
  }
}

// Draws a frame with its scene's prepared arrays (built once, while planning); writes each
// scene's PLY when its first frame comes up.
class FrameDrawer {
 public:
  FrameDrawer(const RenderPlan& plan, int threads) : plan_(plan) { options_.threads = threads; }

  // Draws into `spare` (a written frame's framebuffer) when it has the frame's size and
  // planes: cleared, it is the framebuffer render() would make, and its pages are already
  // faulted in (an HD frame with AOVs has 100 MB of them).
  Framebuffer draw(const FramePlan& frame, std::optional<Framebuffer> spare) {
    const ScenePlan& scene = plan_.scenes[frame.scene];
    if (frame.scene != current_scene_) {
      current_scene_ = frame.scene;
      if (!scene.mesh_path.empty()) writePly(scene.mesh_path, scene.prepared->worldGeometry());
    }
    const ImageSettings& image = scene.prepared->scene().image;
    if (spare && spare->width() == image.width && spare->height() == image.height &&
        spare->hasAovs() == frame.write_aovs) {
      spare->clear(image.clear_color);
      scene.prepared->draw(frame.camera, *spare, options_.threads);
      return std::move(*spare);
    }
    spare.reset();  // freed before its replacement is made: no more framebuffers than frames in flight
    options_.aovs = frame.write_aovs;
    return scene.prepared->render(frame.camera, options_);
  }

 private:
  const RenderPlan& plan_;
  RenderOptions options_;
  int current_scene_ = -1;
};

// Meshes asked for by scenes none of whose frames are drawn (all skipped, or an empty shard
// of a single frame) are still written, so the PLY does not depend on what was left to do.
void writeMeshesOfUndrawnScenes(const RenderPlan& plan) {
  std::vector<bool> drawn(plan.scenes.size(), false);
  for (const FramePlan& frame : plan.frames) drawn[frame.scene] = true;
  for (std::size_t i = 0; i < plan.scenes.size(); ++i) {
    if (!drawn[i] && !plan.scenes[i].mesh_path.empty()) {
      writePly(plan.scenes[i].mesh_path, plan.scenes[i].prepared->worldGeometry());
    }
  }
}

}  // namespace

void renderPlannedFrames(const RenderPlan& plan, const FramePipelineOptions& options, ProgressBar& progress) {
  writeMeshesOfUndrawnScenes(plan);
  FrameHandOver hand_over(std::max(1, options.frames_in_flight));
  std::exception_ptr write_error;
  std::thread writer([&] {
    try {
      while (std::optional<DrawnFrame> frame = hand_over.take()) {
        writeFrame(*frame, options);
        hand_over.written(std::move(frame->framebuffer));
        frame.reset();
        progress.frameDone();
      }
    } catch (...) {
      write_error = std::current_exception();
      hand_over.abort();
    }
  });
  std::exception_ptr draw_error;
  try {
    FrameDrawer drawer(plan, options.threads);
    for (const FramePlan& frame : plan.frames) {
      if (!hand_over.reserve()) break;
      Framebuffer framebuffer = drawer.draw(frame, hand_over.takeSpare());
      hand_over.push(DrawnFrame{&frame, frameScene(plan, frame), std::move(framebuffer)});
    }
  } catch (...) {
    draw_error = std::current_exception();
  }
  hand_over.close();
  writer.join();
  if (write_error) std::rethrow_exception(write_error);
  if (draw_error) std::rethrow_exception(draw_error);
}

}  // namespace ffraster
