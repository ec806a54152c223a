// The `drogue` executable: one table of subcommands. Exit status: 0 on success, 2 for bad
// usage or bad input (InputError, a malformed command line), 1 for an internal error.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glog/logging.h>
#include <opencv2/core/utils/logger.hpp>

#include "drogue/exe/commands.h"
#include "drogue/util/error.h"

namespace {

// `message` on one line: newlines become spaces, trailing white space is dropped.
std::string OneLine(std::string message) {
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  message.erase(message.find_last_not_of(' ') + 1);
  return message;
}

}  // namespace

int main(int argc, char** argv) {
  // Ceres reports expected numerical failures through glog (a degenerate double-Gaussian
  // fit's rank-deficient covariance); the stages already report them in their results
  // ("lost" with the reason), so the command keeps glog to fatal errors.
  FLAGS_minloglevel = google::GLOG_FATAL;
  // Exactly one line reaches stderr for an error, ours: OpenCV's logging (FileStorage's
  // "[ERROR:0@...] persistence.cpp" before our message naming the file) is silenced, and
  // videoio does not try GStreamer, which prints its own warnings for a file it cannot open
  // (FFmpeg reads the videos).
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  setenv("OPENCV_VIDEOIO_PRIORITY_GSTREAMER", "0", 1);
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
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      found = found || sub->get_name() == word;
      known += (known.empty() ? "" : ", ") + sub->get_name();
    }
    if (!found) {
      std::fprintf(stderr, "drogue: error: '%s': unknown subcommand (known: %s)\n", word.c_str(),
                   known.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "drogue: error: %s\n", OneLine(e.what()).c_str());
    return 2;
  } catch (const drogue::InputError& e) {
    std::fprintf(stderr, "drogue: error: %s\n", OneLine(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drogue: internal error: %s\n", OneLine(e.what()).c_str());
    return 1;
  }
  return 0;
}
