// The `drogue` executable: one table of subcommands. Exit status: 0 on success, 2 for bad
// usage or bad input (InputError, a malformed command line), 1 for an internal error.
#include <cstdio>
#include <exception>
#include <vector>

#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include "drogue/exe/commands.h"
#include "drogue/util/error.h"

int main(int argc, char** argv) {
  // Ceres reports expected numerical failures through glog (a degenerate double-Gaussian
  // fit's rank-deficient covariance); the stages already report them in their results
  // ("lost" with the reason), so the command keeps glog to fatal errors.
  FLAGS_minloglevel = google::GLOG_FATAL;
  CLI::App app{
      "drogue: finds the center point of an aerial-refueling drogue in a calibrated stereo "
      "camera pair, without markers, to sub-pixel precision."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show the help of every subcommand");
  // The table of subcommands, one line each.
  const std::vector<void (*)(CLI::App&)> commands = {
      drogue::AddEvalCommand,
      drogue::AddLocateCommand,
      drogue::AddMatchCommand,
      drogue::AddTrackCommand,
      drogue::AddCalibCommand,
      drogue::AddCalibrateCommand,
      drogue::AddRenderCommand,
      drogue::AddTrainDetectorCommand,
      drogue::AddExperimentCommand,
      drogue::AddDiagnoseCommand,
  };
  for (auto add : commands) add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const drogue::InputError& e) {
    std::fprintf(stderr, "drogue: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drogue: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
