#include "drogue/util/image_io.h"

#include <unistd.h>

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
  return std::nullopt;
}

cv::Mat ReadGrayImage(const std::string& path) {
  CheckRegularFile(path, "image file");
  if (const std::optional<cv::Size> size = ImageSizeFromHeader(path)) {
    CheckInput(static_cast<std::int64_t>(size->width) * size->height <= kMaxImagePixels,
               path + ": the header claims " + std::to_string(size->width) + "x" +
                   std::to_string(size->height) + " px, more than the limit of " +
                   std::to_string(kMaxImagePixels) + " px");
  }
  cv::Mat image;
  {
    const StderrSilenced silenced;
    try {
      image = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {  // OpenCV's own size limit, for the other formats
      image.release();
    }
  }
  CheckInput(!image.empty(), path + ": not a readable image");
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257);
  CheckInput(image.type() == CV_8UC1, path + ": unsupported pixel format");
  return image;
}

}  // namespace drogue
