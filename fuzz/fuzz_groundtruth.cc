// A dataset's groundtruth.csv (dataset/groundtruth.h).
#include "drogue/dataset/groundtruth.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = drogue::WriteFuzzInput(data, size, "groundtruth.csv");
  drogue::IgnoringInputError([&] { drogue::ReadGroundTruth(path); });
  return 0;
}
