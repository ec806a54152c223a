#include "drogue/camera/calibration_import.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/persistence.hpp>

#include "drogue/camera/calibration_io.h"
#include "drogue/util/error.h"

namespace drogue {
namespace {

namespace fs = std::filesystem;

// The fixture's figures are the paper's, written with 5 decimals, and parsed exactly.
constexpr double kExact = 1e-9;
const std::string kTestdata = DROGUE_CAMERA_TESTDATA_DIR;
const std::string kPaperFixture = kTestdata + "/paper_Calib_Results_stereo.m";

class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() /
              ("drogue_calibration_import_test_" + std::to_string(getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (path_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The paper fixture with the statement of `variable` replaced by `statement` ("" drops it).
std::string PaperFixtureWith(const std::string& variable, const std::string& statement) {
  const std::regex line("(^|\\n)" + variable + " = [^\\n]*");
  return std::regex_replace(ReadFile(kPaperFixture), line, "$1" + statement);
}

// Runs `load` and returns the InputError's message ("" if nothing was thrown).
template <typename F>
std::string InputErrorOf(F load) {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void ExpectSameRig(const StereoRig& a, const StereoRig& b, double tolerance) {
  EXPECT_EQ(a.image_size, b.image_size);
  EXPECT_LT(cv::norm(a.K1 - b.K1), tolerance);
  EXPECT_LT(cv::norm(a.K2 - b.K2), tolerance);
  EXPECT_LT(cv::norm(a.D1 - b.D1), tolerance);
  EXPECT_LT(cv::norm(a.D2 - b.D2), tolerance);
  EXPECT_LT(cv::norm(a.R - b.R), tolerance);
  EXPECT_LT(cv::norm(a.T_mm - b.T_mm), tolerance);
}

// PaperRig() without its assumed distortion: what the paper fixture holds (kc = 0).
StereoRig PaperRigWithoutDistortion() {
  StereoRig rig = PaperRig();
  rig.D1 = rig.D2 = {};
  return rig;
}

// Writes `rig` the way OpenCV's stereo_calib sample does: intrinsics (D as 1x14, the
// coefficients beyond 5 zero) and extrinsics with R T R1 R2 P1 P2 Q; no image size.
void WriteOpenCvSampleFiles(const StereoRig& rig, const std::string& intrinsics_path,
                            const std::string& extrinsics_path) {
  cv::Mat D1 = cv::Mat::zeros(1, 14, CV_64F), D2 = cv::Mat::zeros(1, 14, CV_64F);
  for (int i = 0; i < 5; ++i) {
    D1.at<double>(i) = rig.D1[i];
    D2.at<double>(i) = rig.D2[i];
  }
  cv::FileStorage intrinsics(intrinsics_path, cv::FileStorage::WRITE);
  intrinsics << "M1" << cv::Mat(rig.K1) << "D1" << D1 << "M2" << cv::Mat(rig.K2) << "D2" << D2;
  intrinsics.release();
  cv::FileStorage extrinsics(extrinsics_path, cv::FileStorage::WRITE);
  extrinsics << "R" << cv::Mat(rig.R) << "T" << cv::Mat(rig.T_mm) << "R1" << cv::Mat(rig.R)
             << "R2" << cv::Mat::eye(3, 3, CV_64F) << "P1" << cv::Mat::eye(3, 4, CV_64F) << "P2"
             << cv::Mat::eye(3, 4, CV_64F) << "Q" << cv::Mat::eye(4, 4, CV_64F);
}

TEST(BouguetImport, PaperFixtureGivesBackThePrintedFiguresExactly) {
  const StereoRig rig = ImportBouguetStereo(kPaperFixture);
  // fc, om (as R through Rodrigues) and T are the paper's; cc is the assumed image center
  // (967.5, 727.5) and kc = 0, as the fixture's comments state.
  ExpectSameRig(rig, PaperRigWithoutDistortion(), kExact);
  EXPECT_DOUBLE_EQ(rig.K1(0, 0), 2788.27261);
  EXPECT_DOUBLE_EQ(rig.K2(1, 1), 2805.90578);
  EXPECT_DOUBLE_EQ(rig.T_mm[0], -234.21569);
}

TEST(BouguetImport, PrincipalPointAndSkewAreTakenOverInOpenCvsPixelOrigin) {
  // Bouguet's toolbox and OpenCV both put (0,0) at the upper-left pixel's center, so cc is
  // K(0,2), K(1,2) unchanged (a MATLAB Computer Vision Toolbox export would need -1).
  const TempDir dir;
  std::string text = PaperFixtureWith("cc_left", "cc_left = [ 960.25 ; 730.75 ];");
  text = std::regex_replace(text, std::regex("alpha_c_left = [^\\n]*"), "alpha_c_left = 0.002;");
  const StereoRig rig = ImportBouguetStereo(dir.Write("skewed.m", text));
  EXPECT_DOUBLE_EQ(rig.K1(0, 2), 960.25);
  EXPECT_DOUBLE_EQ(rig.K1(1, 2), 730.75);
  EXPECT_NEAR(rig.K1(0, 1), 0.002 * 2788.27261, kExact);
}

TEST(BouguetImport, ToleratesCommentsOtherVariablesAndMatlabSyntax) {
  const TempDir dir;
  const std::string text =
      "% header comment\n\n"
      "calib_name_left = 'left';  format_image_left = 'bmp';\n"
      "KK_left = [fc_left(1) alpha_c_left*fc_left(1) cc_left(1);0 fc_left(2) cc_left(2) ; 0 0 1];\n"
      "fc_left = [ 2788.27261 , 2788.50299 ]'; % a transposed row\n"
      "cc_left = [ 967.5\n 727.5 ];\n"
      "kc_left = [ 0 ; 0 ; 0 ; 0 ; 0 ];\n"
      "fc_right = [ 2806.12065 ; 2805.90578 ]; cc_right = [ 967.5 ; 727.5 ];\n"
      "kc_right = [0;0;0;0;0];   fc_right_error = [ 1.3 ; 1.4 ];\n"
      "om = [ -4.59e-3 ; -0.00033 ; +0.00418 ];\n"
      "T = [ -234.21569 ; 0.56396 ; 2.83945 ];\n"
      "R = rodrigues(om);\n"
      "nx = 1936;\nny = 1456;\n";
  ExpectSameRig(ImportBouguetStereo(dir.Write("messy.m", text)), PaperRigWithoutDistortion(),
                kExact);
}

TEST(BouguetImport, BadFilesThrowInputErrorNamingTheFileAndVariable) {
  const TempDir dir;
  struct Case {
    std::string variable, statement, expected;
  };
  const std::vector<Case> cases = {
      {"om", "", "missing variable om"},
      {"T", "T = [ 1 ; 2 ];", "variable T must have 3 values, found 2"},
      {"fc_left", "fc_left = [ NaN ; 2788.5 ];", "variable fc_left: 'NaN' is not a finite number"},
      {"cc_left", "cc_left = [ 1226.6xyz ; 727.5 ];", "variable cc_left: '1226.6xyz' is not a"},
      {"cc_right", "cc_right = [ 0x4c2 ; 727.5 ];", "variable cc_right: '0x4c2' is not a"},
      {"T", "T = [ 1e999 ; 0 ; 0 ];", "variable T: '1e999' is not a finite number"},
      {"nx", "nx = 1936;\nnx = 640;", "variable nx is assigned 2 times"},
      {"ny", "ny = 99999999999;", "variables nx, ny must be integers in 1..100000"},
      {"fc_right", "fc_right = [ 0 ; 2805.9 ];", "variable fc_right has a non-positive focal"},
      {"kc_left", "kc_left = [ 0 ; zero ; 0 ; 0 ; 0 ];", "variable kc_left: 'zero' is not a number"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.Write("bad_" + c.variable + ".m",
                                       PaperFixtureWith(c.variable, c.statement));
    const std::string message = InputErrorOf([&] { ImportBouguetStereo(path); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

TEST(BouguetImport, ImageSizeComesFromNxNyOrTheOptionAndMustAgree) {
  const TempDir dir;
  const std::string no_size =
      dir.Write("no_size.m", std::regex_replace(ReadFile(kPaperFixture),
                                                std::regex("\\n(nx|ny) = [^\\n]*"), ""));
  EXPECT_NE(InputErrorOf([&] { ImportBouguetStereo(no_size); }).find("--image-size"),
            std::string::npos);
  EXPECT_EQ(ImportBouguetStereo(no_size, cv::Size(1936, 1456)).image_size, cv::Size(1936, 1456));
  EXPECT_NE(InputErrorOf([&] { ImportBouguetStereo(kPaperFixture, cv::Size(640, 480)); })
                .find("differs"),
            std::string::npos);
}

TEST(OpenCvImport, RigWrittenInTheSampleFormatComesBackExactly) {
  const TempDir dir;
  const StereoRig rig = PaperRig();
  WriteOpenCvSampleFiles(rig, dir.Path("intrinsics.yml"), dir.Path("extrinsics.yml"));
  ExpectSameRig(
      ImportOpenCvStereoCalib(dir.Path("intrinsics.yml"), dir.Path("extrinsics.yml"),
                              rig.image_size),
      rig, kExact);
  const std::string message = InputErrorOf(
      [&] { ImportOpenCvStereoCalib(dir.Path("intrinsics.yml"), dir.Path("extrinsics.yml")); });
  EXPECT_NE(message.find("no image size"), std::string::npos) << message;
}

TEST(OpenCvImport, ShippedSampleIntrinsicsImportWithTheGivenImageSize) {
  const std::string intrinsics = std::string(DROGUE_OPENCV_SAMPLES_DIR) + "/intrinsics.yml";
  ASSERT_TRUE(fs::exists(intrinsics)) << intrinsics << " missing (package opencv-doc)";
  const StereoRig rig = ImportOpenCvStereoCalib(
      intrinsics, kTestdata + "/opencv_sample_extrinsics.yml", cv::Size(640, 480));
  // M1 of the shipped file.
  EXPECT_NEAR(rig.K1(0, 0), 5.3480326845051309e+02, kExact);
  EXPECT_NEAR(rig.K1(0, 2), 3.3568643204394891e+02, kExact);
  EXPECT_NEAR(rig.D2[0], -1.6916358306948096e-01, kExact);
  // T of the fixture, run with -s=25 (mm).
  EXPECT_NEAR(rig.T_mm[0], -8.3567717367076895e+01, kExact);
}

TEST(OpenCvImport, RationalDistortionOfTheOpenCv46SampleIsRefusedNamingTheKey) {
  const std::string intrinsics = kTestdata + "/opencv_sample_intrinsics_rational.yml";
  const std::string message = InputErrorOf([&] {
    ImportOpenCvStereoCalib(intrinsics, kTestdata + "/opencv_sample_extrinsics.yml",
                            cv::Size(640, 480));
  });
  EXPECT_NE(message.find(intrinsics + ": key D1 has a non-zero coefficient 8"),
            std::string::npos)
      << message;
}

TEST(OpenCvImport, BadKeysThrowInputErrorNamingTheFileAndKey) {
  const TempDir dir;
  const std::string extrinsics = dir.Path("extrinsics.yml");
  WriteOpenCvSampleFiles(PaperRig(), dir.Path("good.yml"), extrinsics);
  struct Case {
    std::string name, yaml, expected;
  };
  const std::string d = "D1: [0, 0, 0, 0, 0]\nM2: !!opencv-matrix\n  rows: 3\n  cols: 3\n"
                        "  dt: d\n  data: [2800, 0, 967.5, 0, 2800, 727.5, 0, 0, 1]\n"
                        "D2: [0, 0, 0, 0, 0]\n";
  const std::vector<Case> cases = {
      {"missing", "%YAML:1.0\n" + d, "missing key M1"},
      {"shape",
       "%YAML:1.0\nM1: !!opencv-matrix\n  rows: 2\n  cols: 3\n  dt: d\n"
       "  data: [2800, 0, 967.5, 0, 2800, 727.5]\n" + d,
       "key M1 must be 3x3, found 2x3"},
      {"nonfinite",
       "%YAML:1.0\nM1: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
       "  data: [.NaN, 0, 967.5, 0, 2800, 727.5, 0, 0, 1]\n" + d,
       "key M1 has a non-finite value"},
      {"focal",
       "%YAML:1.0\nM1: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
       "  data: [-2800, 0, 967.5, 0, 2800, 727.5, 0, 0, 1]\n" + d,
       "key M1 has a non-positive focal length"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.Write(c.name + ".yml", c.yaml);
    const std::string message =
        InputErrorOf([&] { ImportOpenCvStereoCalib(path, extrinsics, cv::Size(1936, 1456)); });
    EXPECT_NE(message.find(path + ": " + c.expected), std::string::npos) << message;
  }
}

TEST(LoadAnyCalibration, PicksTheFormatFromTheContent) {
  const TempDir dir;
  const StereoRig rig = PaperRig();
  // Names that say nothing of the format: only the content decides.
  const std::string canonical = dir.Path("a.dat");
  WriteStereoRig(rig, canonical);
  const std::string bouguet = dir.Write("b.dat", ReadFile(kPaperFixture));
  WriteOpenCvSampleFiles(rig, dir.Path("c.dat"), dir.Path("d.dat"));
  EXPECT_EQ(DetectCalibrationFormat(canonical), CalibrationFormat::kCanonical);
  EXPECT_EQ(DetectCalibrationFormat(bouguet), CalibrationFormat::kBouguet);
  EXPECT_EQ(DetectCalibrationFormat(dir.Path("c.dat")), CalibrationFormat::kOpenCvSample);
  ExpectSameRig(LoadAnyCalibration(canonical), rig, kExact);
  ExpectSameRig(LoadAnyCalibration(bouguet), PaperRigWithoutDistortion(), kExact);
  ExpectSameRig(LoadAnyCalibration(dir.Path("c.dat"), dir.Path("d.dat"), rig.image_size), rig,
                kExact);
}

TEST(LoadAnyCalibration, ConvertingToCanonicalAndBackKeepsTheRig) {
  const TempDir dir;
  const StereoRig imported = LoadAnyCalibration(kPaperFixture);
  WriteStereoRig(imported, dir.Path("calib.yaml"));
  ExpectSameRig(LoadAnyCalibration(dir.Path("calib.yaml")), imported, kExact);
}

TEST(LoadAnyCalibration, UnknownOrMismatchedFilesThrowInputErrorNamingTheFile) {
  const TempDir dir;
  const std::string text = dir.Write("notes.txt", "just some text\n");
  EXPECT_NE(InputErrorOf([&] { LoadAnyCalibration(text); }).find(text), std::string::npos);
  const std::string yaml = dir.Write("other.yml", "%YAML:1.0\nfoo: 1\n");
  EXPECT_NE(InputErrorOf([&] { LoadAnyCalibration(yaml); }).find("neither key K1"),
            std::string::npos);
  const std::string missing = dir.Path("missing.yaml");
  EXPECT_NE(InputErrorOf([&] { LoadAnyCalibration(missing); }).find(missing), std::string::npos);
  const std::string canonical = dir.Path("calib.yaml");
  WriteStereoRig(PaperRig(), canonical);
  EXPECT_NE(InputErrorOf([&] { LoadAnyCalibration(canonical, "", cv::Size(640, 480)); })
                .find("but the calibration is for 1936x1456"),
            std::string::npos);
}

// --- ROS camera_calibration and Kalibr ---

// The numbers, 17 significant digits, `per_line` to a line, as in a ROS camera_info's data.
std::string YamlList(const double* values, int count, int per_line) {
  std::string text = "[";
  for (int i = 0; i < count; ++i) {
    text += cv::format("%.17g", values[i]) + (i + 1 < count ? "," : "]");
    if (i + 1 < count) text += (i + 1) % per_line == 0 ? "\n          " : " ";
  }
  return text;
}

std::string RosMatrixText(const std::string& key, const cv::Mat& m) {
  const cv::Mat d = m.isContinuous() ? m : m.clone();
  return key + ":\n  rows: " + std::to_string(d.rows) + "\n  cols: " + std::to_string(d.cols) +
         "\n  data: " + YamlList(d.ptr<double>(), d.rows * d.cols, d.cols) + "\n";
}

// Writes `rig` as ROS camera_calibration's stereo output does: the rectification of
// cv::stereoRectify (which camera_calibration calls) with the baseline in metres.
void WriteRosPair(const StereoRig& rig, const std::string& left_path,
                  const std::string& right_path) {
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(rig.K1, rig.D1, rig.K2, rig.D2, rig.image_size, rig.R, rig.T_mm / 1000.0, R1,
                    R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0);
  const auto write = [&](const std::string& path, const std::string& name, const cv::Matx33d& K,
                         const cv::Vec<double, 5>& D, const cv::Mat& R, const cv::Mat& P) {
    std::ofstream(path) << "image_width: " << rig.image_size.width
                        << "\nimage_height: " << rig.image_size.height
                        << "\ncamera_name: " << name << "\n"
                        << RosMatrixText("camera_matrix", cv::Mat(K))
                        << "distortion_model: plumb_bob\n"
                        << RosMatrixText("distortion_coefficients", cv::Mat(D).t())
                        << RosMatrixText("rectification_matrix", R)
                        << RosMatrixText("projection_matrix", P);
  };
  write(left_path, "narrow_stereo/left", rig.K1, rig.D1, R1, P1);
  write(right_path, "narrow_stereo/right", rig.K2, rig.D2, R2, P2);
}

// Writes `rig` (k3 = 0) as Kalibr's camchain.yaml, T_cn_cnm1 in metres.
void WriteKalibrCamchain(const StereoRig& rig, const std::string& path) {
  std::ofstream out(path);
  for (int i = 0; i < 2; ++i) {
    const cv::Matx33d& K = i == 0 ? rig.K1 : rig.K2;
    const cv::Vec<double, 5>& D = i == 0 ? rig.D1 : rig.D2;
    out << "cam" << i << ":\n";
    if (i == 1) {
      out << "  T_cn_cnm1:\n";
      for (int r = 0; r < 3; ++r) {
        const double row[4] = {rig.R(r, 0), rig.R(r, 1), rig.R(r, 2), rig.T_mm[r] / 1000.0};
        out << "  - " << YamlList(row, 4, 4) << "\n";
      }
      out << "  - [0.0, 0.0, 0.0, 1.0]\n";
    }
    const double intrinsics[4] = {K(0, 0), K(1, 1), K(0, 2), K(1, 2)};
    const double width_height[2] = {double(rig.image_size.width), double(rig.image_size.height)};
    out << "  cam_overlaps: [" << 1 - i << "]\n  camera_model: pinhole\n"
        << "  distortion_coeffs: " << YamlList(D.val, 4, 4) << "\n"
        << "  distortion_model: radtan\n  intrinsics: " << YamlList(intrinsics, 4, 4) << "\n"
        << "  resolution: " << YamlList(width_height, 2, 2) << "\n"
        << "  rostopic: /cam" << i << "/image_raw\n";
  }
}

// `text` with its first `from` replaced by `to`.
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(RosImport, PaperRigWrittenAsCameraCalibrationsStereoOutputComesBackTo1e9) {
  const TempDir dir;
  const StereoRig rig = PaperRig();
  WriteRosPair(rig, dir.Path("left.yaml"), dir.Path("right.yaml"));
  EXPECT_EQ(DetectCalibrationFormat(dir.Path("left.yaml")), CalibrationFormat::kRosCameraInfo);
  ExpectSameRig(ImportRosStereo(dir.Path("left.yaml"), dir.Path("right.yaml")), rig, kExact);
  ExpectSameRig(LoadAnyCalibration(dir.Path("left.yaml"), dir.Path("right.yaml")), rig, kExact);
  // A vertical pair: the baseline is in P(1,3) of the lower camera.
  StereoRig vertical = rig;
  vertical.T_mm = cv::Vec3d(0.56396, -234.21569, 2.83945);
  WriteRosPair(vertical, dir.Path("top.yaml"), dir.Path("bottom.yaml"));
  ExpectSameRig(ImportRosStereo(dir.Path("top.yaml"), dir.Path("bottom.yaml")), vertical, kExact);
}

TEST(RosImport, BadFilesThrowOneMessageNamingTheFileAndKey) {
  const TempDir dir;
  WriteRosPair(PaperRig(), dir.Path("left.yaml"), dir.Path("right.yaml"));
  const std::string left = ReadFile(dir.Path("left.yaml"));
  const std::string right = dir.Path("right.yaml");
  struct Case {
    std::string from, to, expected;
  };
  const std::vector<Case> cases = {
      {"plumb_bob", "equidistant", "key distortion_model is 'equidistant'; drogue reads only 'plumb_bob'"},
      {"data: [2788.27261", "data: [2788.27261xyz", "key camera_matrix.data[0]"},
      {"camera_matrix:\n  rows: 3", "camera_matrix:\n  rows: 2", "key camera_matrix must be 3x3, found 2x3"},
      {"projection_matrix", "projection_matrx", "missing key projection_matrix"},
      {"image_width: 1936", "image_width: 0x790", "key image_width"},
      {"rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [",
       "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [2", "key rectification_matrix is not a rotation"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.Write("bad.yaml", Replaced(left, c.from, c.to));
    const std::string message = InputErrorOf([&] { ImportRosStereo(path, right); });
    EXPECT_NE(message.find(path + ": "), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
  // The left file twice, no right file, sizes that differ.
  EXPECT_NE(InputErrorOf([&] { ImportRosStereo(dir.Path("left.yaml"), dir.Path("left.yaml")); })
                .find("is it the right camera's file?"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { LoadAnyCalibration(dir.Path("left.yaml")); })
                .find("give the right camera's file too"),
            std::string::npos);
  const std::string small = dir.Write("small.yaml", Replaced(left, "image_width: 1936", "image_width: 640"));
  EXPECT_NE(InputErrorOf([&] { ImportRosStereo(small, right); }).find("differs from"),
            std::string::npos);
}

TEST(KalibrImport, PaperRigWrittenAsCamchainComesBackTo1e9) {
  const TempDir dir;
  const StereoRig rig = PaperRig();  // k3 = 0: radtan holds it exactly
  WriteKalibrCamchain(rig, dir.Path("camchain.yaml"));
  EXPECT_EQ(DetectCalibrationFormat(dir.Path("camchain.yaml")), CalibrationFormat::kKalibr);
  ExpectSameRig(ImportKalibrCamchain(dir.Path("camchain.yaml")), rig, kExact);
  ExpectSameRig(LoadAnyCalibration(dir.Path("camchain.yaml")), rig, kExact);
}

TEST(KalibrImport, OtherModelsAndBadEntriesAreRefusedByName) {
  const TempDir dir;
  WriteKalibrCamchain(PaperRig(), dir.Path("camchain.yaml"));
  const std::string good = ReadFile(dir.Path("camchain.yaml"));
  struct Case {
    std::string from, to, expected;
  };
  const std::vector<Case> cases = {
      {"distortion_model: radtan\n  intrinsics: [2806",
       "distortion_model: equidistant\n  intrinsics: [2806",
       "key cam1.distortion_model is 'equidistant'; drogue reads only 'radtan'"},
      {"camera_model: pinhole", "camera_model: omni", "key cam0.camera_model is 'omni'"},
      {"  - [0.0, 0.0, 0.0, 1.0]\n", "", "key cam1.T_cn_cnm1 must be 4 rows of 4 numbers"},
      {"[0.0, 0.0, 0.0, 1.0]", "[0.0, 0.0, 1.0, 1.0]", "the last row must be [0, 0, 0, 1]"},
      {"resolution: [1936, 1456]\n  rostopic: /cam1", "resolution: [640, 480]\n  rostopic: /cam1",
       "key cam1.resolution 640x480 differs from cam0's 1936x1456"},
      {"intrinsics: [2788.27261", "intrinsics: [-2788.27261", "key cam0.intrinsics has a non-positive"},
      {"cam1:", "cam2:", "missing key cam1"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.Write("bad.yaml", Replaced(good, c.from, c.to));
    const std::string message = InputErrorOf([&] { LoadAnyCalibration(path); });
    EXPECT_NE(message.find(path + ": "), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
  EXPECT_NE(InputErrorOf([&] { LoadAnyCalibration(dir.Path("camchain.yaml"), dir.Path("x")); })
                .find("a second calibration file is read only with"),
            std::string::npos);
}

TEST(ParseImageSize, ReadsWidthByHeightAndRejectsOtherText) {
  EXPECT_EQ(ParseImageSize("1936x1456", "--image-size"), cv::Size(1936, 1456));
  for (const std::string bad : {"1936", "1936x", "0x10", "10x-5", "10x10x", "axb"}) {
    EXPECT_NE(InputErrorOf([&] { ParseImageSize(bad, "--image-size"); }).find("--image-size"),
              std::string::npos)
        << bad;
  }
}

}  // namespace
}  // namespace drogue
