#include "drogue/camera/chessboard_calibration.h"

#include <glob.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"
#include "drogue/util/image_io.h"

namespace drogue {
namespace {

using Corners = std::vector<cv::Point2f>;

// Flags the stage sets itself, or that leave drogue's 5-coefficient lens model.
constexpr int kRefusedFlags = cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_INTRINSIC |
                              cv::CALIB_RATIONAL_MODEL | cv::CALIB_THIN_PRISM_MODEL |
                              cv::CALIB_TILTED_MODEL;

std::string SizeText(cv::Size size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

// The corner searches still running on detached threads. At process exit it waits up to
// kExitWait for them, since a search given up after its timeout that is still inside OpenCV
// when the process tears OpenCV's thread pool down crashes the exit. Statics are destroyed
// in the reverse order of their construction, so OpenCV's pool (made on its first parallel
// loop) is made before this static: its destructor then runs first.
class RunningSearches {
 public:
  static RunningSearches& Get() {
    static RunningSearches& searches = *[] {
      cv::parallel_for_(cv::Range(0, 2), [](const cv::Range&) {});
      static RunningSearches made;
      return &made;
    }();
    return searches;
  }
  void Start() {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++running_;
  }
  void End() {
    const std::lock_guard<std::mutex> lock(mutex_);
    --running_;
    ended_.notify_all();
  }
  ~RunningSearches() {
    constexpr std::chrono::seconds kExitWait(30);
    std::unique_lock<std::mutex> lock(mutex_);
    ended_.wait_for(lock, kExitWait, [this] { return running_ == 0; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable ended_;
  int running_ = 0;
};

// The board's corners, or nothing if not all were found or the search timed out. The search
// runs on a detached thread rather than in std::async: the future of std::async blocks in its
// destructor until the search ends, so a hung search would hang the caller anyway.
std::optional<Corners> FindCorners(const cv::Mat& gray, const ChessboardCalibrationOptions& options,
                                   bool& timed_out) {
  const cv::Size board = options.board_size;
  auto search = std::make_shared<std::packaged_task<std::optional<Corners>()>>(
      [gray, board]() -> std::optional<Corners> {
        Corners corners;
        const bool found = cv::findChessboardCorners(
            gray, board, corners,
            cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
        if (!found) return std::nullopt;
        return corners;
      });
  std::future<std::optional<Corners>> result = search->get_future();
  RunningSearches& running = RunningSearches::Get();
  running.Start();
  std::thread([search, &running] {
    (*search)();
    running.End();
  }).detach();
  if (result.wait_for(std::chrono::duration<double>(options.corner_timeout_s)) !=
      std::future_status::ready) {
    timed_out = true;
    return std::nullopt;
  }
  std::optional<Corners> corners = result.get();
  if (corners) {
    const int w = options.subpix_half_window_px;
    cv::cornerSubPix(gray, *corners, cv::Size(w, w), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
  }
  return corners;
}

}  // namespace

std::vector<std::string> GlobSorted(const std::string& pattern) {
  glob_t matches{};
  std::vector<std::string> paths;
  if (glob(pattern.c_str(), 0, nullptr, &matches) == 0) {
    paths.assign(matches.gl_pathv, matches.gl_pathv + matches.gl_pathc);
  }
  globfree(&matches);
  std::sort(paths.begin(), paths.end());
  return paths;
}

void ChessboardCalibrationOptions::Check() const {
  CheckInput(board_size.width >= 2 && board_size.height >= 2,
             "board_size: needs at least 2x2 inner corners, got " + SizeText(board_size));
  CheckInput(board_size.width != board_size.height,
             "board_size: a square board (" + SizeText(board_size) +
                 ") has an ambiguous orientation; use one with different column and row counts");
  CheckInput(std::isfinite(square_mm) && square_mm > 0, "square_mm: must be positive");
  CheckInput(std::isfinite(corner_timeout_s) && corner_timeout_s > 0,
             "corner_timeout_s: must be positive");
  CheckInput(subpix_half_window_px >= 1, "subpix_half_window_px: must be at least 1");
  CheckInput((calibration_flags & kRefusedFlags) == 0,
             "calibration_flags: CALIB_USE_INTRINSIC_GUESS and CALIB_FIX_INTRINSIC are set by "
             "the stage; rational, thin-prism and tilted models are outside drogue's lens model");
  CheckInput(min_pairs >= 3, "min_pairs: must be at least 3");
}

ChessboardCalibrationResult CalibrateStereoChessboard(const ChessboardCalibrationOptions& options,
                                                      const std::vector<std::string>& left_paths,
                                                      const std::vector<std::string>& right_paths,
                                                      const ChessboardProgress& progress) {
  options.Check();
  CheckInput(!left_paths.empty(), "calibration images: no left images");
  CheckInput(left_paths.size() == right_paths.size(),
             "calibration images: " + std::to_string(left_paths.size()) + " left but " +
                 std::to_string(right_paths.size()) + " right images");

  ChessboardCalibrationResult result;
  const int count = static_cast<int>(left_paths.size());
  cv::Size image_size;
  std::string first_path;
  std::vector<std::vector<cv::Point2f>> left_corners, right_corners;
  for (int i = 0; i < count; ++i) {
    ChessboardPair pair;
    pair.left_path = left_paths[i];
    pair.right_path = right_paths[i];
    const cv::Mat left = ReadGrayImage(pair.left_path);
    const cv::Mat right = ReadGrayImage(pair.right_path);
    if (i == 0) {
      image_size = left.size();
      first_path = pair.left_path;
    }
    for (const auto& [path, image] : {std::pair(pair.left_path, left),
                                      std::pair(pair.right_path, right)}) {
      CheckInput(image.size() == image_size, path + ": image is " + SizeText(image.size()) +
                                                 " but " + first_path + " is " +
                                                 SizeText(image_size));
    }
    std::optional<Corners> found_left = FindCorners(left, options, pair.timed_out);
    // A pair is useless without both boards: skip the right search if the left one failed.
    std::optional<Corners> found_right;
    if (found_left) found_right = FindCorners(right, options, pair.timed_out);
    pair.found_left = found_left.has_value();
    pair.found_right = found_right.has_value();
    pair.used = pair.found_left && pair.found_right;
    if (pair.used) {
      left_corners.push_back(*found_left);
      right_corners.push_back(*found_right);
      ++result.used_pairs;
    } else {
      ++result.skipped_pairs;
    }
    result.pairs.push_back(pair);
    if (progress) progress(i, count, pair);
  }
  if (result.used_pairs < options.min_pairs) {
    result.message = "the board was found in both images of " + std::to_string(result.used_pairs) +
                     " of " + std::to_string(count) + " pairs; need at least " +
                     std::to_string(options.min_pairs);
    return result;
  }

  std::vector<cv::Point3f> board_points_mm;
  for (int r = 0; r < options.board_size.height; ++r) {
    for (int c = 0; c < options.board_size.width; ++c) {
      board_points_mm.emplace_back(static_cast<float>(c * options.square_mm),
                                   static_cast<float>(r * options.square_mm), 0.0f);
    }
  }
  const std::vector<std::vector<cv::Point3f>> object_points(left_corners.size(), board_points_mm);

  cv::Mat K1, D1, K2, D2;
  std::vector<cv::Mat> unused_rvecs, unused_tvecs;
  result.rms_left_px = cv::calibrateCamera(object_points, left_corners, image_size, K1, D1,
                                           unused_rvecs, unused_tvecs, options.calibration_flags);
  result.rms_right_px = cv::calibrateCamera(object_points, right_corners, image_size, K2, D2,
                                            unused_rvecs, unused_tvecs, options.calibration_flags);
  // Joint refinement (CALIB_USE_INTRINSIC_GUESS) rather than CALIB_FIX_INTRINSIC: started
  // from the mono solutions (the good start stereoCalibrate alone lacks), it lets the
  // intrinsics move with R, T so that both cameras agree on one board pose per pair, which
  // is what triangulation relies on. It can only lower the stereo RMS.
  cv::Mat R, T, E, F, per_pair_rms_px;
  result.rms_stereo_px = cv::stereoCalibrate(
      object_points, left_corners, right_corners, K1, D1, K2, D2, image_size, R, T, E, F,
      per_pair_rms_px, options.calibration_flags | cv::CALIB_USE_INTRINSIC_GUESS,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));

  for (int i = 0, used = 0; i < count; ++i) {
    ChessboardPair& pair = result.pairs[i];
    if (!pair.used) continue;
    pair.rms_left_px = per_pair_rms_px.at<double>(used, 0);
    pair.rms_right_px = per_pair_rms_px.at<double>(used, 1);
    ++used;
  }
  result.rig.image_size = image_size;
  result.rig.K1 = cv::Matx33d(K1);
  result.rig.D1 = cv::Vec<double, 5>(D1.reshape(1, 1));
  result.rig.K2 = cv::Matx33d(K2);
  result.rig.D2 = cv::Vec<double, 5>(D2.reshape(1, 1));
  result.rig.R = cv::Matx33d(R);
  result.rig.T_mm = cv::Vec3d(T.reshape(1, 3));
  try {
    result.rig.Check();
  } catch (const InputError& e) {
    result.message = std::string("the calibration is not usable: ") + e.what();
    return result;
  }
  result.success = true;
  result.message = "calibrated from " + std::to_string(result.used_pairs) + " of " +
                   std::to_string(count) + " pairs";
  return result;
}

}  // namespace drogue
