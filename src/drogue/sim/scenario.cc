#include "drogue/sim/scenario.h"

#include <set>

#include <opencv2/calib3d.hpp>

#include "drogue/dataset/dataset.h"
#include "drogue/util/error.h"
#include "drogue/util/timer.h"

namespace drogue {

DroguePose PoseAtTime(const ScenarioFrame& frame, double t_s) {
  DroguePose pose = frame.pose;
  pose.rim_center_in_left_mm += t_s * frame.velocity_mm_per_s;
  cv::Matx33d turn;
  cv::Rodrigues(frame.angular_velocity_deg_per_s * (t_s * CV_PI / 180), turn);
  pose.rotation_left_from_drogue = turn * pose.rotation_left_from_drogue;
  return pose;
}

StereoFrame RenderScenarioFrame(const Scenario& scenario, int index) {
  CheckInput(index >= 0 && index < static_cast<int>(scenario.frames.size()),
             "scenario " + scenario.name + ": no frame " + std::to_string(index));
  const ScenarioFrame& f = scenario.frames[index];
  std::vector<DroguePose> exposure_poses;
  if (f.sensor.exposure_ms > 0 && f.drogue_visible) {
    const int n = f.sensor.exposure_subframes;
    for (int k = 0; k < n; ++k) {
      exposure_poses.push_back(PoseAtTime(f, ((k + 0.5) / n - 0.5) * f.sensor.exposure_ms / 1000));
    }
  }
  RenderOptions render = scenario.render;
  render.depth_maps = f.sensor.enabled && f.sensor.focus_distance_mm > 0;
  StereoFrame frame = RenderStereo(
      render, scenario.rig, scenario.model,
      f.drogue_visible ? std::optional<DroguePose>(f.pose) : std::nullopt,
      MakeBackground(f.background), f.lighting, f.probe, exposure_poses);
  frame.left = ApplySensor(f.sensor, frame.left_radiance, Camera::kLeft, scenario.seed, index,
                           frame.left_inverse_depth, scenario.rig.K1(0, 0));
  frame.right = ApplySensor(f.sensor, frame.right_radiance, Camera::kRight, scenario.seed, index,
                            frame.right_inverse_depth, scenario.rig.K2(0, 0));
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
