// The calibration readers (camera/calibration_io.h, calibration_import.h): the canonical
// file, the OpenCV sample's intrinsics (with R T in the same file) and Bouguet's .m, told
// apart by content as `drogue calib convert` does; read once without and once with an image
// size given on the command line (--size), which the importers check against the file's.
#include "drogue/camera/calibration_import.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = drogue::WriteFuzzInput(data, size, "calib.yaml");
  drogue::IgnoringInputError([&] { drogue::LoadAnyCalibration(path); });
  drogue::IgnoringInputError([&] { drogue::LoadAnyCalibration(path, "", cv::Size(640, 480)); });
  return 0;
}
