#include "drogue/util/image_io.h"

#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"
#include "drogue/util/file.h"

namespace drogue {
namespace {

// Big-endian unsigned integer of `bytes` bytes read from `in` (0 at the end of the file).
std::uint32_t ReadBigEndian(std::istream& in, int bytes) {
  std::uint32_t value = 0;
  for (int i = 0; i < bytes; ++i) value = (value << 8) | static_cast<std::uint8_t>(in.get());
  return in ? value : 0;
}

std::optional<cv::Size> SizeIfPositive(std::uint32_t width, std::uint32_t height) {
  // Sizes beyond int are clamped: they are refused as too large all the same.
  constexpr std::uint32_t kIntMax = 0x7fffffff;
  if (width == 0 || height == 0) return std::nullopt;
  return cv::Size(static_cast<int>(std::min(width, kIntMax)),
                  static_cast<int>(std::min(height, kIntMax)));
}

// PNG: the 8-byte signature, then the IHDR chunk (length, "IHDR", width, height).
std::optional<cv::Size> PngSize(std::istream& in) {
  char chunk[4];
  in.seekg(12);
  if (!in.read(chunk, 4) || std::string(chunk, 4) != "IHDR") return std::nullopt;
  const std::uint32_t width = ReadBigEndian(in, 4);
  const std::uint32_t height = ReadBigEndian(in, 4);
  return SizeIfPositive(width, height);
}

// JPEG: the segments after SOI up to the first start of frame (SOF0..SOF15 except DHT C4,
// JPG C8, DAC CC), whose payload is precision, height, width.
std::optional<cv::Size> JpegSize(std::istream& in) {
  in.seekg(2);
  while (in) {
    if (in.get() != 0xFF) return std::nullopt;
    int marker = in.get();
    while (marker == 0xFF) marker = in.get();  // fill bytes
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8)) continue;  // no payload
    if (marker == 0xD9 || marker == 0xDA || marker < 0) return std::nullopt;  // EOI, SOS
    const std::uint32_t length = ReadBigEndian(in, 2);
    if (length < 2) return std::nullopt;
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      in.get();  // sample precision
      const std::uint32_t height = ReadBigEndian(in, 2);
      const std::uint32_t width = ReadBigEndian(in, 2);
      return SizeIfPositive(width, height);
    }
    in.seekg(length - 2, std::ios::cur);
  }
  return std::nullopt;
}

// Little-endian unsigned integer of `bytes` bytes read from `in` (0 at the end of the file).
std::uint32_t ReadLittleEndian(std::istream& in, int bytes) {
  std::uint32_t value = 0;
  for (int i = 0; i < bytes; ++i) value |= std::uint32_t{static_cast<std::uint8_t>(in.get())} << (8 * i);
  return in ? value : 0;
}

// BMP: the file header (14 bytes), then the DIB header's size; a 12-byte core header holds
// 16-bit width and height, the others 32-bit signed ones (a negative height is top-down).
std::optional<cv::Size> BmpSize(std::istream& in) {
  in.seekg(14);
  const std::uint32_t header_bytes = ReadLittleEndian(in, 4);
  if (header_bytes == 12) {
    const std::uint32_t width = ReadLittleEndian(in, 2);
    return SizeIfPositive(width, ReadLittleEndian(in, 2));
  }
  const auto width = static_cast<std::int32_t>(ReadLittleEndian(in, 4));
  const auto height = static_cast<std::int32_t>(ReadLittleEndian(in, 4));
  if (width <= 0 || height == 0 || height == INT32_MIN) return std::nullopt;
  return SizeIfPositive(static_cast<std::uint32_t>(width),
                        static_cast<std::uint32_t>(height < 0 ? -height : height));
}

// PNM (P1..P6): the magic, then width and height as decimal text, with '#' comments.
std::optional<cv::Size> PnmSize(std::istream& in) {
  in.seekg(2);
  std::uint32_t values[2] = {0, 0};
  for (std::uint32_t& value : values) {
    int c = in.get();
    while (c == '#' || std::isspace(c)) {
      if (c == '#') {
        while (c != '\n' && c != '\r' && c != EOF) c = in.get();
      }
      c = in.get();
    }
    int digits = 0;
    for (; std::isdigit(c) && digits < 10; c = in.get(), ++digits) {
      value = static_cast<std::uint32_t>(std::min<std::uint64_t>(
          std::uint64_t{value} * 10 + static_cast<std::uint32_t>(c - '0'), 0xffffffffu));
    }
    if (digits == 0 || !(std::isspace(c) || c == '#')) return std::nullopt;
    in.unget();
  }
  return SizeIfPositive(values[0], values[1]);
}

// TIFF (classic, either byte order): the first image file directory's ImageWidth (256) and
// ImageLength (257) entries, SHORT or LONG.
std::optional<cv::Size> TiffSize(std::istream& in, bool big_endian) {
  const auto read = [&](int bytes) {
    return big_endian ? ReadBigEndian(in, bytes) : ReadLittleEndian(in, bytes);
  };
  in.seekg(4);
  in.seekg(read(4));
  const std::uint32_t entries = read(2);
  std::uint32_t width = 0, height = 0;
  for (std::uint32_t i = 0; i < entries && in; ++i) {
    const std::uint32_t tag = read(2);
    const std::uint32_t type = read(2);
    read(4);  // count
    // A SHORT sits in the first two bytes of the four-byte value field.
    const std::uint32_t value = read(type == 3 ? 2 : 4);
    if (type == 3) read(2);
    if (type != 3 && type != 4) continue;
    if (tag == 256) width = value;
    if (tag == 257) height = value;
  }
  return SizeIfPositive(width, height);
}

// Sends stderr (file descriptor 2) to a temporary file while any decode is running.
// libpng's default warning and error handlers, which OpenCV's PNG decoder keeps, print
// "libpng warning: ...\n" there; other threads (the progress line of a run whose frames are
// decoded on a reader thread) may write meanwhile. Decodes running in parallel share one
// redirection: the first one in starts it; the last one out ends it and passes on what was
// written except libpng's lines. Both switches hold stderr's stdio lock, so that no other
// thread's line is split or passed by what is passed on. (libpng writes its message and its
// newline in two calls: a line another thread writes between them goes with libpng's.)
class StderrSilenced {
 public:
  StderrSilenced() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (users_++ > 0) return;
    capture_ = std::tmpfile();
    if (!capture_) return;  // then libpng's lines get through
    flockfile(stderr);
    std::fflush(stderr);
    saved_ = dup(2);
    if (saved_ >= 0) dup2(fileno(capture_), 2);
    funlockfile(stderr);
  }
  ~StderrSilenced() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (--users_ > 0 || !capture_) return;
    flockfile(stderr);
    std::fflush(stderr);
    if (saved_ >= 0) {
      dup2(saved_, 2);
      close(saved_);
      saved_ = -1;
      std::string text;
      std::rewind(capture_);
      for (int c; (c = std::fgetc(capture_)) != EOF;) text.push_back(static_cast<char>(c));
      for (std::size_t at; (at = text.find("libpng ")) != std::string::npos;) {
        const std::size_t end = text.find('\n', at);
        text.erase(at, end == std::string::npos ? std::string::npos : end + 1 - at);
      }
      std::fwrite(text.data(), 1, text.size(), stderr);
      std::fflush(stderr);
    }
    funlockfile(stderr);
    std::fclose(capture_);
    capture_ = nullptr;
  }
  StderrSilenced(const StderrSilenced&) = delete;
  StderrSilenced& operator=(const StderrSilenced&) = delete;

 private:
  static inline std::mutex mutex_;  // guards the members below
  static inline int users_ = 0;     // decodes running
  static inline std::FILE* capture_ = nullptr;
  static inline int saved_ = -1;    // the real stderr while redirected
};

}  // namespace

std::optional<cv::Size> ImageSizeFromHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  if (!in.read(magic, 8)) return std::nullopt;
  if (std::string(magic, 8) == "\x89PNG\r\n\x1a\n") return PngSize(in);
  if (static_cast<std::uint8_t>(magic[0]) == 0xFF && static_cast<std::uint8_t>(magic[1]) == 0xD8) {
    return JpegSize(in);
  }
  const std::string start(magic, 4);
  if (start.compare(0, 2, "BM") == 0) return BmpSize(in);
  if (magic[0] == 'P' && magic[1] >= '1' && magic[1] <= '6') return PnmSize(in);
  if (start == std::string("II*\0", 4)) return TiffSize(in, false);
  if (start == std::string("MM\0*", 4)) return TiffSize(in, true);
  return std::nullopt;
}

cv::Mat ReadGrayImage(const std::string& path) {
  CheckRegularFile(path, "image file");
  const std::optional<cv::Size> size = ImageSizeFromHeader(path);
  CheckInput(size.has_value(), path + ": not a PNG, JPEG, BMP, PGM/PPM or TIFF image (or its "
                                      "header is damaged)");
  CheckInput(static_cast<std::int64_t>(size->width) * size->height <= kMaxImagePixels,
             path + ": the header claims " + std::to_string(size->width) + "x" +
                 std::to_string(size->height) + " px, more than the limit of " +
                 std::to_string(kMaxImagePixels) + " px");
  cv::Mat image;
  {
    const StderrSilenced silenced;
    try {
      image = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {  // an assertion of the decoder's
      image.release();
    }
  }
  CheckInput(!image.empty(), path + ": not a readable image");
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257);
  CheckInput(image.type() == CV_8UC1, path + ": unsupported pixel format");
  return image;
}

}  // namespace drogue
