// A results file of JSON lines (dataset/results.h), read as `drogue eval` reads it (malformed
// lines reported) and as a strict reader does (the first malformed line throws).
#include "drogue/dataset/results.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = drogue::WriteFuzzInput(data, size, "results.jsonl");
  drogue::ReadReport report;
  drogue::IgnoringInputError([&] { drogue::ReadResults(path, &report); });
  drogue::IgnoringInputError([&] { drogue::ReadResults(path, nullptr); });
  return 0;
}
