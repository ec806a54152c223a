// `drogue locate`: the center of the drogue in one stereo pair, given a box around it.
#include <cstdio>
#include <memory>
#include <string>

#include "drogue/camera/calibration_io.h"
#include "drogue/dataset/image_io.h"
#include "drogue/detect/detector.h"
#include "drogue/dataset/results.h"
#include "drogue/exe/commands.h"
#include "drogue/exe/locate_flags.h"
#include "drogue/pipeline/debug_images.h"
#include "drogue/pipeline/locator.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

struct LocateArgs {
  std::string calib, left, right, box, debug_dir;
  int frame = 0;
  LocateFlags flags;
};

void RunLocate(const LocateArgs& args) {
  const StereoRig rig = ReadStereoRig(args.calib);
  const cv::Mat left = ReadGrayImage(args.left);
  const cv::Mat right = ReadGrayImage(args.right);
  CheckImageSize(rig, left.size(), args.left);
  CheckImageSize(rig, right.size(), args.right);
  CheckInput(left.size() == right.size(), args.right + ": size differs from " + args.left);
  const LocateOptions options = args.flags.ToOptions();
  const Locator locator(options, rig);
  cv::Rect2d box;
  if (args.box.empty()) {
    // No box: stage 1's detector finds the drogue (the best detection).
    const DetectionResult detection = CreateDetector(DetectorOptions{})->Detect(left);
    if (!detection.success) {
      FrameResult lost;
      lost.frame = args.frame;
      lost.method = options.method;
      lost.message = "detect: " + detection.message;
      std::printf("%s\n", ToJsonLine(lost).c_str());
      return;
    }
    box = detection.detections.front().box_full_px &
          cv::Rect2d(0, 0, rig.image_size.width, rig.image_size.height);
  } else {
    box = ParseBox(args.box, rig.image_size, options.roi.min_size_px);
  }
  const LocateResult located = locator.Locate(left, right, box);
  if (!args.debug_dir.empty()) WriteDebugImages(args.debug_dir, located);
  std::printf("%s\n", ToJsonLine(locator.ToFrameResult(args.frame, located)).c_str());
}

}  // namespace

void AddLocateCommand(CLI::App& app) {
  auto args = std::make_shared<LocateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "locate",
      "Finds the drogue's center point in one stereo pair, in a box around the drogue in the "
      "raw left image (--box, or found by the detector without it). Prints one JSON object in the results format (center_px in raw "
      "left pixels; status \"lost\" and no center when the method cannot decide).");
  cmd->add_option("--calib", args->calib, "Calibration file (canonical YAML)")->required();
  cmd->add_option("--left", args->left, "Left image")->required();
  cmd->add_option("--right", args->right, "Right image")->required();
  cmd->add_option("--box", args->box,
                  "Box around the drogue in the raw left image: x,y,w,h (px); without it the "
                  "detector finds the drogue");
  cmd->add_option("--frame", args->frame, "Frame number written in the result")->capture_default_str();
  cmd->add_option("--debug", args->debug_dir,
                  "Write pictures of the stages into this directory (ROI pair, matches, depth "
                  "map, midline profiles)");
  args->flags.Add(*cmd);
  cmd->callback([args] { RunLocate(*args); });
}

}  // namespace drogue
