#include "drogue/sim/scenario.h"

#include "drogue/util/error.h"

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

}  // namespace drogue
