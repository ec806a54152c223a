// `drogue render`: renders a simulated stereo scenario into a dataset directory.
#include <cstdio>
#include <ctime>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "drogue/camera/calibration_import.h"
#include "drogue/dataset/dataset.h"
#include "drogue/exe/commands.h"
#include "drogue/exe/flag_checks.h"
#include "drogue/sim/scenario_library.h"
#include "drogue/util/error.h"
#include "drogue/util/progress.h"
#include "drogue/util/timer.h"

namespace drogue {
namespace {

struct RenderArgs {
  std::string scenario;
  std::string scenario_file;
  std::string out;
  std::string calib;
  std::uint64_t seed = 1;
  bool seed_given = false;
};

void RunRender(const RenderArgs& args) {
  const Timer total;
  const std::clock_t cpu_start = std::clock();
  const Scenario scenario = SelectScenario(
      args.scenario, args.scenario_file,
      args.seed_given ? std::optional<std::uint64_t>(args.seed) : std::nullopt,
      args.calib.empty() ? std::nullopt : std::optional<StereoRig>(LoadAnyCalibration(args.calib)));
  const int num_frames = static_cast<int>(scenario.frames.size());
  CheckInput(num_frames > 0, (args.calib.empty() ? "--scenario " + args.scenario : "--calib " + args.calib) +
                                 ": no frame of scenario " + scenario.name +
                                 " puts the drogue inside both images");

  Progress progress("render " + scenario.name, num_frames);
  const RenderSummary rendered =
      RenderDataset(scenario, args.out, [&](int done, const std::string& note) {
        if (!note.empty()) std::fprintf(stderr, "render: %s\n", note.c_str());
        progress.Update(done);
      });
  progress.Finish();
  const nlohmann::json summary = {
      {"scenario", scenario.name},
      {"out", args.out},
      {"frames", num_frames},
      {"skipped_frames", scenario.skipped_frames},
      {"seed", scenario.seed},
      {"image_size", {scenario.rig.image_size.width, scenario.rig.image_size.height}},
      {"seconds_per_pair", rendered.render_ms / 1000 / num_frames},
      {"seconds_total", total.ElapsedMs() / 1000},
      // All threads' CPU time: on a loaded machine wall time says little about the work.
      {"cpu_seconds_total", static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC},
      {"backgrounds", rendered.notes}};
  std::printf("%s\n", summary.dump().c_str());
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a simulated stereo scenario (ray-cast drogue, photo or sky background, sensor "
      "model) "
      "into a dataset directory: OUT/calib.yaml, OUT/left/NNNNNN.png, OUT/right/NNNNNN.png, "
      "OUT/groundtruth.csv (frame,u,v,X,Y,Z,ax,ay,az: the coupling center in raw left "
      "pixels and in the left frame, mm, and the drogue axis; a frame has a row only when "
      "that center projects inside the left image). Named scenarios: the paper's sweeps "
      "(paper, paper-horizontal, paper-vertical, offsets), hard (random attitude, 1.5-4 m, "
      "noise, light), sequence (smooth approach), and for stage 1: enter-leave (the drogue "
      "leaves and re-enters the view), fast (30-60 px/frame), scale (4 m to 1.5 m and back), "
      "attitude (yaw and pitch swings to +-15 deg), occlusion (the refueling probe closes in "
      "and covers the coupling); negatives (no drogue); smoke (2 frames); and for real-world "
      "appearance: glare, backlit, motion-blur, exposure, compressed, realistic (a seeded "
      "random mix of all). Each is described "
      "in src/drogue/sim/scenario_library.h. Prints a one-line JSON summary on stdout, progress on "
      "stderr.");
  std::string names;
  for (const std::string& n : NamedScenarioNames()) names += (names.empty() ? "" : ", ") + n;
  auto* scenario = cmd->add_option("--scenario", args->scenario, "Named scenario: " + names);
  auto* file = cmd->add_option("--scenario-file", args->scenario_file,
                               "Scenario YAML file (format in src/drogue/sim/scenario_file.h; example "
                               "files in data/scenarios/)");
  scenario->excludes(file);
  file->excludes(scenario);
  cmd->add_option("--out", args->out, "Output dataset directory (created)")->required();
  cmd->add_option("--calib", args->calib,
                  "Render with the rig of this calibration file (any one-file format of "
                  "`drogue calib convert`) instead of the paper's rig (or the scenario file's)");
  auto* seed = cmd->add_option("--seed", args->seed,
                               "Seed of the noise and of random scenario choices (default 1; a "
                               "scenario file's own seed otherwise)")
                   ->check(SeedFlag());
  cmd->footer(
      "Named scenarios (offsets from the rig axis, distance = rim plane z in mm):\n"
      "  smoke             2 frames near 2000 mm\n"
      "  paper-horizontal  X sweeps -200..200 mm at 3 (Y, distance), 33 frames\n"
      "  paper-vertical    Y sweeps -400..400 mm at 3 (X, distance), 33 frames\n"
      "  paper             the paper's 10 groups (5 horizontal, 5 vertical sweeps) at "
      "1850..2150 mm, 100 frames\n"
      "  offsets           X = 0, +-200, +-400 and Y = +-200, +-400 at 2000 mm, 9 frames\n"
      "  hard              40 random frames: attitude +-15 deg, 1500..4000 mm, strong noise\n"
      "  sequence          30 frames of smooth approach 3000 -> 1800 mm, for tracking\n"
      "  negatives         20 background-only frames, for detector training\n"
      "Appearance (sky, sun, materials, sensor effects; the ground truth stays exact; with\n"
      "motion blur it is the pose at mid-exposure):\n"
      "  glare             40 frames: metal coupling, glossy canopy panels, sun behind the rig\n"
      "                    5-40 deg off axis (glints, a partly lit bore), sky\n"
      "  backlit           40 frames: the sun ahead, 3-22 deg off axis, bright sky and halo\n"
      "  motion-blur       40 frames: figure eight up to ~0.9 m/s, exposure 4-10 ms\n"
      "  exposure          40 frames: gains 0.5..2, left/right differ by up to 2x, vignetting\n"
      "  compressed        40 frames: JPEG quality 15..60\n"
      "  realistic         60 frames: a random mix of all (sky, tanker, sun, blur, defocus,\n"
      "                    gains, vignetting, JPEG), one seed\n"
      "The appearance keys of a scenario file: src/drogue/sim/scenario_file.h.");
  cmd->callback([args, seed, scenario, file]() {
    CheckInput(scenario->count() + file->count() == 1,
               "render: give exactly one of --scenario NAME or --scenario-file FILE");
    args->seed_given = seed->count() > 0;
    RunRender(*args);
  });
}

}  // namespace drogue
