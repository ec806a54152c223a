#include "drogue/sim/scenario.h"

#include <set>

#include "drogue/dataset/dataset.h"
#include "drogue/util/error.h"
#include "drogue/util/timer.h"

namespace drogue {

StereoFrame RenderScenarioFrame(const Scenario& scenario, int index) {
  CheckInput(index >= 0 && index < static_cast<int>(scenario.frames.size()),
             "scenario " + scenario.name + ": no frame " + std::to_string(index));
  const ScenarioFrame& f = scenario.frames[index];
  StereoFrame frame = RenderStereo(
      scenario.render, scenario.rig, scenario.model,
      f.drogue_visible ? std::optional<DroguePose>(f.pose) : std::nullopt,
      MakeBackground(f.background), f.lighting, f.probe);
  frame.left = ApplySensor(f.sensor, frame.left_radiance, Camera::kLeft, scenario.seed, index);
  frame.right = ApplySensor(f.sensor, frame.right_radiance, Camera::kRight, scenario.seed, index);
  if (frame.ground_truth) frame.ground_truth->frame = index;
  return frame;
}

RenderSummary RenderDataset(const Scenario& scenario, const std::string& out_dir,
                            const std::function<void(int, const std::string&)>& on_frame) {
  const int num_frames = static_cast<int>(scenario.frames.size());
  CheckInput(num_frames > 0,
             "scenario " + scenario.name + ": no frame puts the drogue inside both images");
  DatasetWriter writer(out_dir, scenario.rig);
  RenderSummary summary;
  std::set<std::string> notes;
  for (int i = 0; i < num_frames; ++i) {
    const Timer timer;
    const StereoFrame frame = RenderScenarioFrame(scenario, i);
    summary.render_ms += timer.ElapsedMs();
    writer.Add(i, frame.left, frame.right, frame.ground_truth);
    const bool new_note = notes.insert(frame.message).second;
    if (on_frame) on_frame(i + 1, new_note ? frame.message : "");
  }
  writer.Finish();
  summary.frames = num_frames;
  summary.notes.assign(notes.begin(), notes.end());
  return summary;
}

}  // namespace drogue
