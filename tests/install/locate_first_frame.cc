// locate_first_frame DIR TOLERANCE_PX: renders the smoke scenario on the paper's rig at half
// size into the dataset DIR, finds the drogue in frame 0 as `drogue locate` does without a
// box (stage 1, then stages 2-3), prints its results line and exits with 0 when the center
// is within TOLERANCE_PX of the ground truth, 1 otherwise.
#include <cmath>
#include <cstdio>
#include <string>

#include "drogue/pipeline/stage_one.h"
#include "drogue/sim/scenario_library.h"

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  drogue::RenderDataset(drogue::MakeNamedScenario("smoke", 1, drogue::SmallPaperRig({968, 728})), argv[1]);
  const drogue::Dataset dataset = drogue::Dataset::Open(argv[1]);
  const drogue::Locator locator(drogue::LocateOptions{}, dataset.rig());
  const drogue::LocatedFrame located = drogue::StageOne({}).Locate(locator, dataset.Load(0));
  const drogue::FrameResult result = drogue::ToFrameResult(locator, 0, located);
  std::printf("%s\n", drogue::ToJsonLine(result).c_str());
  const auto truth = dataset.GroundTruthFor(0);
  return result.ok && truth &&
                 std::hypot(result.center_px->x - truth->center_px.x,
                            result.center_px->y - truth->center_px.y) <= std::stod(argv[2])
             ? 0
             : 1;
}
