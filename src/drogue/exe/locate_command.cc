// `drogue locate`: the center of the drogue in one stereo pair, in a given box or found by
// stage 1.
#include <cstdio>
#include <limits>
#include <memory>
#include <string>

#include "drogue/camera/calibration_import.h"
#include "drogue/camera/calibration_io.h"
#include "drogue/util/image_io.h"
#include "drogue/dataset/dataset.h"
#include "drogue/dataset/results.h"
#include "drogue/exe/commands.h"
#include "drogue/exe/flag_checks.h"
#include "drogue/exe/locate_flags.h"
#include "drogue/pipeline/box_source.h"
#include "drogue/pipeline/debug_images.h"
#include "drogue/pipeline/locator.h"
#include "drogue/pipeline/stage_one.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

struct LocateArgs {
  std::string calib, calib_right, left, right, box, debug_dir;
  bool box_given = false;  // --box was given (an empty box is an error, not "no box")
  int frame = 0;
  LocateFlags flags;
};

void RunLocate(const LocateArgs& args) {
  const StereoRig rig = LoadAnyCalibration(args.calib, args.calib_right);
  const cv::Mat left = ReadGrayImage(args.left);
  const cv::Mat right = ReadGrayImage(args.right);
  CheckImageSize(rig, left.size(), args.left);
  CheckImageSize(rig, right.size(), args.right);
  CheckInput(left.size() == right.size(), args.right + ": size differs from " + args.left);
  const Locator locator(args.flags.ToOptions(), rig);
  LocatedFrame located;
  if (!args.box_given) {
    // No box: stage 1 as on the first frame of `drogue track` (verified detection).
    located = StageOne(StageOneOptions{}).Locate(locator, {args.frame, left, right, "", {}, {}});
  } else {
    located.located = locator.Locate(
        left, right, ParseBox(args.box, rig.image_size, locator.options().roi.min_size_px));
  }
  if (!args.debug_dir.empty() && located.located) WriteDebugImages(args.debug_dir, *located.located);
  std::printf("%s\n", ToJsonLine(ToFrameResult(locator, args.frame, located)).c_str());
}

}  // namespace

void AddLocateCommand(CLI::App& app) {
  auto args = std::make_shared<LocateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "locate",
      "Finds the drogue's center point in one stereo pair, in a box around the drogue in the "
      "raw left image (--box, or found without it by stage 1 as `drogue track` finds it in "
      "its first frame: the detector's candidates verified by stages 2-3). Prints one JSON "
      "object in the results format (center_px in raw left pixels; status \"lost\" and no "
      "center when the method cannot decide).");
  cmd->add_option("--calib", args->calib, kCalibHelp)->required();
  cmd->add_option("--calib-right", args->calib_right, kCalibRightHelp);
  cmd->add_option("--left", args->left, "Left image")->required();
  cmd->add_option("--right", args->right, "Right image")->required();
  CLI::Option* box = cmd->add_option("--box", args->box,
                  "Box around the drogue in the raw left image: x,y,w,h (px); without it stage 1 "
                  "(verified detection) finds the drogue");
  cmd->add_option("--frame", args->frame, "Frame number written in the result")
      ->check(IntegerIn(0, std::numeric_limits<int>::max()))
      ->capture_default_str();
  cmd->add_option("--debug", args->debug_dir,
                  "Write pictures of the stages into this directory (ROI pair, matches, depth "
                  "map, midline profiles)");
  args->flags.Add(*cmd);
  cmd->callback([args, box] {
    args->box_given = box->count() > 0;
    RunLocate(*args);
  });
}

}  // namespace drogue
