// The Python module `drogue` (pybind11): the library's calibration readers, the locator
// (stages 2-3, or stage 1 first without a box), the per-frame pipeline, the simulator's
// render and the evaluation, each a thin wrapper of the functions the `drogue` command calls.
//
// Images are 8-bit gray numpy arrays, wrapped as cv::Mat without a copy (a copy only when
// their columns are not contiguous). Results are dicts with the keys of the results format
// (dataset/results.h), made from the same JSON line the command prints. InputError becomes
// ValueError with our message; any other library error RuntimeError.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include <glog/logging.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "drogue/camera/calibration_import.h"
#include "drogue/camera/calibration_io.h"
#include "drogue/center/methods.h"
#include "drogue/dataset/results.h"
#include "drogue/eval/metrics.h"
#include "drogue/pipeline/locator.h"
#include "drogue/pipeline/sequence.h"
#include "drogue/pipeline/stage_one.h"
#include "drogue/sim/scenario_library.h"
#include "drogue/util/error.h"
#include "drogue/util/image_io.h"

namespace py = pybind11;

namespace drogue {
namespace {

// JSON text (a results line, a report) as Python objects, by Python's own json module.
py::object FromJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

// A numpy array of a fixed-size OpenCV matrix or vector (a copy: the rig owns its values).
template <typename T>
py::array_t<double> ToNumpy(const T& m) {
  if constexpr (T::cols == 1) {
    return py::array_t<double>(T::rows, m.val);
  } else {
    return py::array_t<double>({T::rows, T::cols}, m.val);
  }
}

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The fixed-size matrix from a numpy array of its shape, or the vector from one of its
// length (any shape); ValueError naming `what` otherwise.
template <typename T>
T FromNumpy(const Doubles& a, const std::string& what) {
  const bool ok = T::cols == 1 ? a.size() == T::rows
                               : a.ndim() == 2 && a.shape(0) == T::rows && a.shape(1) == T::cols;
  CheckInput(ok, what + ": expected " +
                     (T::cols == 1 ? std::to_string(T::rows) + " values"
                                   : "a " + std::to_string(T::rows) + "x" +
                                         std::to_string(T::cols) + " matrix"));
  T m;
  std::copy(a.data(), a.data() + a.size(), m.val);
  return m;
}

// A cv::Mat header over an 8-bit gray image; `keep` holds the array it points into.
cv::Mat GrayImage(py::array image, const std::string& what, py::array& keep) {
  CheckInput(image.dtype().is(py::dtype::of<std::uint8_t>()),
             what + ": expected an 8-bit image (numpy uint8), got " +
                 py::str(image.dtype()).cast<std::string>());
  CheckInput(image.ndim() == 2, what + ": expected a 2-D gray image, got " +
                                    std::to_string(image.ndim()) +
                                    " dimensions (convert color with cv2.cvtColor)");
  if (image.strides(1) != 1 || image.strides(0) < image.shape(1)) {
    image = py::array::ensure(image, py::array::c_style);
  }
  keep = image;
  return cv::Mat(static_cast<int>(image.shape(0)), static_cast<int>(image.shape(1)), CV_8UC1,
                 const_cast<void*>(image.data()), static_cast<std::size_t>(image.strides(0)));
}

// A numpy array owning (through a capsule) the pixels of an 8-bit gray image.
py::array ToNumpyImage(const cv::Mat& image) {
  auto* owner = new cv::Mat(image);
  py::capsule free_owner(owner, [](void* p) { delete static_cast<cv::Mat*>(p); });
  return py::array_t<std::uint8_t>({owner->rows, owner->cols},
                                   {static_cast<py::ssize_t>(owner->step[0]), py::ssize_t{1}},
                                   owner->data, free_owner);
}

// LocateOptions from the method and the keyword options of Locator and Pipeline (named as the
// command's flags: features, fast_threshold, threshold, min_depth, max_depth, grid,
// compensation). TypeError for an unknown option; ValueError for a bad value.
LocateOptions ToLocateOptions(const std::string& method, const py::kwargs& options) {
  LocateOptions o;
  o.method = method;
  for (const auto& [key, value] : options) {
    const std::string name = py::str(key);
    try {
      if (name == "features") {
        o.match.num_features = value.cast<int>();
      } else if (name == "fast_threshold") {
        o.match.fast_threshold = value.cast<int>();
      } else if (name == "threshold") {
        o.segmentation.SetThreshold(py::str(value), "threshold");
      } else if (name == "min_depth") {
        o.roi.min_depth_mm = value.cast<double>();
      } else if (name == "max_depth") {
        o.roi.max_depth_mm = value.cast<double>();
      } else if (name == "grid") {
        o.depth.grid_factor = value.cast<int>();
      } else if (name == "compensation") {
        o.compensate = value.cast<bool>();
      } else {
        throw py::type_error("unknown option '" + name +
                             "' (known: features, fast_threshold, threshold, min_depth, "
                             "max_depth, grid, compensation)");
      }
    } catch (const py::cast_error&) {
      throw py::type_error("option " + name + ": wrong type " +
                           py::str(py::type::of(value)).cast<std::string>());
    }
  }
  o.Check();
  return o;
}

// The rig's image size as (width, height), or a size from such a pair.
py::tuple SizeTuple(cv::Size s) { return py::make_tuple(s.width, s.height); }
cv::Size ToSize(const std::pair<int, int>& wh) { return {wh.first, wh.second}; }

class PyLocator {
 public:
  PyLocator(const StereoRig& rig, const std::string& method, const py::kwargs& options)
      : locator_(ToLocateOptions(method, options), rig) {}

  py::object Locate(py::array left, py::array right,
                    const std::optional<std::tuple<double, double, double, double>>& box,
                    int frame) const {
    py::array keep_left, keep_right;
    const cv::Mat l = GrayImage(left, "left", keep_left);
    const cv::Mat r = GrayImage(right, "right", keep_right);
    CheckInput(frame >= 0, "frame must be non-negative");
    std::string line;
    {
      py::gil_scoped_release release;
      CheckImageSize(locator_.rig(), l.size(), "left");
      CheckImageSize(locator_.rig(), r.size(), "right");
      LocatedFrame located;
      if (box) {
        const auto [x, y, w, h] = *box;
        const cv::Rect2d b(x, y, w, h);
        CheckBox(b, locator_.rig().image_size, locator_.options().roi.min_size_px, "box");
        located.located = locator_.Locate(l, r, b);
      } else {
        // As `drogue locate` without --box: stage 1 as on the first frame of a track.
        Dataset::Frame pair;
        pair.id = frame;
        pair.left = l;
        pair.right = r;
        located = StageOne(StageOneOptions{}).Locate(locator_, pair);
      }
      line = ToJsonLine(ToFrameResult(locator_, frame, located));
    }
    return FromJson(line);
  }

  const Locator& locator() const { return locator_; }

 private:
  Locator locator_;
};

class PyPipeline {
 public:
  PyPipeline(const StereoRig& rig, const std::string& method, const std::string& filter,
             const py::kwargs& options)
      : stage_one_(StageOneOptions{}), runner_(Options(method, filter, options), rig, stage_one_) {}

  py::object Process(py::array left, py::array right, const std::optional<int>& frame) {
    py::array keep_left, keep_right;
    Dataset::Frame f;
    f.left = GrayImage(left, "left", keep_left);
    f.right = GrayImage(right, "right", keep_right);
    f.id = frame.value_or(next_frame_);
    CheckInput(f.id >= 0, "frame must be non-negative");
    std::string line;
    {
      py::gil_scoped_release release;
      CheckImageSize(runner_.locator().rig(), f.left.size(), "left");
      CheckImageSize(runner_.locator().rig(), f.right.size(), "right");
      line = ToJsonLine(runner_.Process(f));
    }
    next_frame_ = f.id + 1;
    return FromJson(line);
  }

  py::dict Summary() const {
    const SequenceSummary s = runner_.Summary();
    py::dict timing;
    for (const auto& [stage, t] : s.timing) {
      timing[py::str(stage)] = py::dict(py::arg("median_ms") = t.median_ms, py::arg("p95_ms") = t.p95_ms);
    }
    return py::dict(py::arg("frames") = s.frames, py::arg("lost") = s.lost,
                    py::arg("detections") = s.detections, py::arg("timing_ms") = timing);
  }

 private:
  static SequenceOptions Options(const std::string& method, const std::string& filter,
                                 const py::kwargs& options) {
    CheckInput(filter == "none" || filter == "kalman",
               "filter '" + filter + "': expected kalman or none");
    SequenceOptions o;
    o.locate = ToLocateOptions(method, options);
    o.filter = filter == "kalman";
    return o;
  }

  StageOne stage_one_;
  SequenceRunner runner_;
  int next_frame_ = 0;
};

}  // namespace
}  // namespace drogue

PYBIND11_MODULE(drogue, m) {
  using namespace drogue;
  // Ceres reports expected numerical failures through glog; the stages report them in their
  // results ("lost" with the reason), as in the command (exe/main.cc).
  FLAGS_minloglevel = google::GLOG_FATAL;
  m.doc() =
      "drogue: finds the center point of an aerial-refueling drogue in a calibrated stereo "
      "pair. Pixels are raw left-image pixels (OpenCV's convention: integer coordinates are "
      "pixel centers), lengths mm in the left camera frame, X_right = R X_left + T.";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  py::class_<StereoRig>(m, "StereoRig",
                        "A calibrated stereo rig (camera/stereo_rig.h): K1, D1 (k1 k2 p1 p2 k3), "
                        "K2, D2, R, T (mm) with X_right = R X_left + T; left is the reference.")
      .def(py::init([](std::pair<int, int> image_size, const Doubles& K1, const Doubles& D1,
                       const Doubles& K2, const Doubles& D2, const Doubles& R, const Doubles& T) {
             StereoRig rig;
             rig.image_size = ToSize(image_size);
             rig.K1 = FromNumpy<cv::Matx33d>(K1, "K1");
             rig.D1 = FromNumpy<cv::Vec<double, 5>>(D1, "D1");
             rig.K2 = FromNumpy<cv::Matx33d>(K2, "K2");
             rig.D2 = FromNumpy<cv::Vec<double, 5>>(D2, "D2");
             rig.R = FromNumpy<cv::Matx33d>(R, "R");
             rig.T_mm = FromNumpy<cv::Vec3d>(T, "T");
             rig.Check();
             return rig;
           }),
           py::arg("image_size"), py::arg("K1"), py::arg("D1"), py::arg("K2"), py::arg("D2"),
           py::arg("R"), py::arg("T"),
           "A rig from its matrices; image_size is (width, height). ValueError for a rig "
           "outside physical limits.")
      .def_property_readonly("image_size", [](const StereoRig& r) { return SizeTuple(r.image_size); },
                             "(width, height), px")
      .def_property_readonly("K1", [](const StereoRig& r) { return ToNumpy(r.K1); }, "left camera matrix, 3x3")
      .def_property_readonly("D1", [](const StereoRig& r) { return ToNumpy(r.D1); }, "left distortion, 5")
      .def_property_readonly("K2", [](const StereoRig& r) { return ToNumpy(r.K2); }, "right camera matrix, 3x3")
      .def_property_readonly("D2", [](const StereoRig& r) { return ToNumpy(r.D2); }, "right distortion, 5")
      .def_property_readonly("R", [](const StereoRig& r) { return ToNumpy(r.R); }, "rotation right_from_left, 3x3")
      .def_property_readonly("T", [](const StereoRig& r) { return ToNumpy(r.T_mm); }, "translation right_from_left, mm, 3")
      .def_property_readonly("baseline_mm", &StereoRig::BaselineMm)
      .def("save", [](const StereoRig& r, const std::string& path) { WriteStereoRig(r, path); },
           py::arg("path"), "Writes the canonical calibration file (OpenCV YAML).")
      .def("__repr__", [](const StereoRig& r) {
        return "StereoRig(" + std::to_string(r.image_size.width) + "x" +
               std::to_string(r.image_size.height) + ", baseline " +
               std::to_string(r.BaselineMm()) + " mm)";
      });

  m.def(
      "load_calibration",
      [](const std::string& path, const std::string& extrinsics,
         const std::optional<std::pair<int, int>>& image_size) {
        return LoadAnyCalibration(path, extrinsics,
                                  image_size ? std::optional(ToSize(*image_size)) : std::nullopt);
      },
      py::arg("path"), py::arg("extrinsics") = "", py::arg("image_size") = py::none(),
      "Reads a stereo calibration in any format drogue reads (camera/calibration_import.h), "
      "told from its content: the canonical YAML, OpenCV's stereo_calib intrinsics.yml (with "
      "extrinsics= its extrinsics.yml), Bouguet's Calib_Results_stereo.m, ROS camera_calibration's "
      "left camera_info (extrinsics= the right one), Kalibr's camchain.yaml. image_size "
      "(width, height) for the formats that do not store it. ValueError naming the file and "
      "the problem.");
  m.def(
      "paper_rig",
      [](const std::optional<std::pair<int, int>>& image_size) {
        return image_size ? SmallPaperRig(ToSize(*image_size)) : PaperRig();
      },
      py::arg("image_size") = py::none(),
      "The paper's rig (1936x1456), or the same rig scaled to image_size (width, height).");
  m.def(
      "read_image", [](const std::string& path) { return ToNumpyImage(ReadGrayImage(path)); },
      py::arg("path"),
      "An image file as an 8-bit gray numpy array (height x width; color converted), with the "
      "command's checks (a regular file; the pixel limit of src/drogue/util/image_io.h).");
  m.def("method_names", &CenterMethodNames, "The center methods (Locator's method=).");

  py::class_<PyLocator>(m, "Locator",
                        "Stages 2-3 of the pipeline on one stereo pair (pipeline/locator.h), as "
                        "`drogue locate`.")
      .def(py::init<const StereoRig&, const std::string&, const py::kwargs&>(), py::arg("rig"),
           py::arg("method") = "stereo-model",
           "Locator(rig, method='stereo-model', **options). Options as the command's flags: "
           "features, fast_threshold, threshold ('otsu', 'none' or a gray level), min_depth, "
           "max_depth (mm), grid, compensation (bool). ValueError for a bad method or value, "
           "TypeError for an unknown option.")
      .def("locate", &PyLocator::Locate, py::arg("left"), py::arg("right"),
           py::arg("box") = py::none(), py::arg("frame") = 0,
           "locate(left, right, box=None, frame=0) -> dict. left, right: 8-bit gray images "
           "(numpy uint8, height x width) of the rig's size, not copied. box: (x, y, w, h) "
           "around the drogue in the raw left image, px; without it stage 1 (the detector's "
           "candidates verified by stages 2-3) finds the drogue. Returns a results line as a "
           "dict: frame, status ('ok' or 'lost'), center_px, center_mm, axis, box, confidence, "
           "sigma_px, method, timing_ms, message (a lost frame has no center and says why).")
      .def_property_readonly("rig", [](const PyLocator& l) { return l.locator().rig(); })
      .def_property_readonly("method", [](const PyLocator& l) { return l.locator().options().method; });

  py::class_<PyPipeline>(m, "Pipeline",
                         "The per-frame loop of `drogue track` (pipeline/sequence.h): detection "
                         "when not tracking, KCF tracking, stages 2-3 verifying every box, the "
                         "optional temporal filter. Stateful: feed it the frames of one stream in "
                         "order, from one thread at a time.")
      .def(py::init<const StereoRig&, const std::string&, const std::string&, const py::kwargs&>(),
           py::arg("rig"), py::arg("method") = "stereo-model", py::arg("filter") = "none",
           "Pipeline(rig, method='stereo-model', filter='none', **options): filter 'kalman' "
           "smooths the 3D center and axis (the method becomes '<method>+kalman'); options as "
           "Locator's.")
      .def("process", &PyPipeline::Process, py::arg("left"), py::arg("right"),
           py::arg("frame") = py::none(),
           "process(left, right, frame=None) -> dict: the next frame's results line, as "
           "Locator.locate's. Frames are numbered from 0 unless given.")
      .def("summary", &PyPipeline::Summary,
           "The frames so far: frames, lost, detections (detector runs), timing_ms (per "
           "stage: median_ms, p95_ms).");

  m.def(
      "render",
      [](const std::string& scenario, const std::string& out_dir,
         const std::optional<std::uint64_t>& seed, const std::optional<StereoRig>& rig) {
        const bool file = scenario.ends_with(".yaml") || scenario.ends_with(".yml");
        Scenario s;
        RenderSummary r;
        {
          py::gil_scoped_release release;
          s = SelectScenario(file ? "" : scenario, file ? scenario : "", seed, rig);
          r = RenderDataset(s, out_dir);
        }
        return py::dict(py::arg("scenario") = s.name, py::arg("out") = out_dir,
                        py::arg("frames") = r.frames, py::arg("skipped_frames") = s.skipped_frames,
                        py::arg("seed") = s.seed, py::arg("image_size") = SizeTuple(s.rig.image_size),
                        py::arg("backgrounds") = r.notes);
      },
      py::arg("scenario"), py::arg("out_dir"), py::arg("seed") = py::none(),
      py::arg("rig") = py::none(),
      "render(scenario, out_dir, seed=None, rig=None) -> dict. Renders a named scenario "
      "(`drogue render --help` lists them; 'smoke' has 2 frames) or a scenario file (a name "
      "ending in .yaml or .yml) into a dataset directory: calib.yaml, left/, right/, "
      "groundtruth.csv. seed and rig replace the scenario's. Returns a summary (scenario, out, "
      "frames, skipped_frames, seed, image_size, backgrounds).");
  m.def(
      "evaluate",
      [](const std::string& dataset_dir, const std::string& results_path) {
        std::string text;
        {
          py::gil_scoped_release release;
          text = ToJson(EvaluateFiles(dataset_dir, results_path)).dump();
        }
        return FromJson(text);
      },
      py::arg("dataset_dir"), py::arg("results_path"),
      "evaluate(dataset_dir, results_path) -> dict: `drogue eval --json`, the accuracy of a "
      "results file (JSON lines) against dataset_dir/groundtruth.csv, per method (definitions "
      "in src/drogue/eval/metrics.h).");
}
