// Frame pipeline: draws the frames of a render plan and writes their files, frame n + 1
// drawing while frame n encodes.
//
// Contract: renderPlannedFrames draws plan.frames in order on the calling thread and hands
// each finished framebuffer to one writer thread, which writes the frame's files (beauty,
// then AOVs, each carrying its stamp, frame_stamp.h) strictly in plan order and reports
// each frame to `progress` once its files are in place. At most `frames_in_flight`
// framebuffers exist at once (drawn or drawing, not yet written), so memory does not grow
// with the number of frames; a written frame's framebuffer is cleared and drawn into again
// by a later frame of the same size and planes (its pages stay faulted in). Each scene's arrays were prepared once, while planning
// (render_plan.h); only the camera changes between frames. A scene's PLY (world geometry)
// is written when its first frame is drawn, or first thing when none of its frames is. The bytes written are those of rendering each frame alone,
// for any thread count. The first exception, from drawing or writing, stops the pipeline:
// frames already written stay, nothing later is written, and it is rethrown here.
#ifndef FFRASTER_APPS_FRAME_PIPELINE_H
#define FFRASTER_APPS_FRAME_PIPELINE_H

#include <apps/progress.h>
#include <apps/render_plan.h>
#include <io/aov_file.h>
#include <io/image_file.h>

namespace ffraster {

struct FramePipelineOptions {
  int threads = 0;           // drawing threads, 0: all cores
  int frames_in_flight = 2;  // >= 1
  AovFileOptions aov_options;
  ImageWriteOptions image_options;
};

void renderPlannedFrames(const RenderPlan& plan, const FramePipelineOptions& options, ProgressBar& progress);

}  // namespace ffraster

#endif  // FFRASTER_APPS_FRAME_PIPELINE_H
