// Image decoding through drogue's reader (util/image_io.h): header limits, then OpenCV's
// decoders for whatever format the content is.
#include "drogue/util/image_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = drogue::WriteFuzzInput(data, size, "image.png");
  drogue::IgnoringInputError([&] { drogue::ReadGrayImage(path); });
  return 0;
}
