// The scenario file reader (sim/scenario_file.h). Files it names (calibration, background
// image) resolve beside the input, in the fuzzer's own directory.
#include "drogue/sim/scenario_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = drogue::WriteFuzzInput(data, size, "scenario.yaml");
  drogue::IgnoringInputError([&] { drogue::LoadScenarioFile(path); });
  return 0;
}
