#include "drogue/util/image_io.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

namespace fs = std::filesystem;

std::string Encoded(const std::string& name, const cv::Mat& image) {
  const fs::path path =
      fs::temp_directory_path() / ("drogue_image_io_test_" + std::to_string(getpid()) + name);
  EXPECT_TRUE(cv::imwrite(path.string(), image));
  return path.string();
}

TEST(ImageSizeFromHeader, ReadsTheSizeOfAnEncodedPngAndJpeg) {
  const cv::Mat image(23, 37, CV_8UC1, cv::Scalar(90));
  for (const std::string ext : {".png", ".jpg"}) {
    const std::string path = Encoded(ext, image);
    EXPECT_EQ(ImageSizeFromHeader(path), cv::Size(37, 23)) << ext;
    EXPECT_EQ(ReadGrayImage(path).size(), cv::Size(37, 23)) << ext;
    fs::remove(path);
  }
  for (const std::string ext : {".bmp", ".pgm", ".ppm", ".tiff"}) {
    const std::string path = Encoded(ext, ext == ".ppm" ? cv::Mat(23, 37, CV_8UC3) : image);
    EXPECT_EQ(ImageSizeFromHeader(path), cv::Size(37, 23)) << ext;
    EXPECT_EQ(ReadGrayImage(path).size(), cv::Size(37, 23)) << ext;
    fs::remove(path);
  }
  // A format whose header is not read is refused, not left to the decoder.
  const std::string webp = Encoded(".webp", image);
  EXPECT_FALSE(ImageSizeFromHeader(webp).has_value());
  EXPECT_THROW(ReadGrayImage(webp), InputError);
  fs::remove(webp);
}

TEST(ImageSizeFromHeader, ReadsABigEndianTiffAndAPnmWithComments) {
  const std::string dir = fs::temp_directory_path().string() + "/drogue_image_io_test_" +
                          std::to_string(getpid());
  // Big-endian TIFF: header, then one directory of two entries, width SHORT 300 and
  // height LONG 70000.
  const std::string tiff = dir + ".tif";
  {
    std::ofstream out(tiff, std::ios::binary);
    const unsigned char bytes[] = {'M', 'M', 0, 42, 0, 0, 0, 8, 0, 2,
                                   1, 0, 0, 3, 0, 0, 0, 1, 0x01, 0x2C, 0, 0,
                                   1, 1, 0, 4, 0, 0, 0, 1, 0, 1, 0x11, 0x70};
    out.write(reinterpret_cast<const char*>(bytes), sizeof(bytes));
  }
  EXPECT_EQ(ImageSizeFromHeader(tiff), cv::Size(300, 70000));
  fs::remove(tiff);
  const std::string pgm = dir + ".pgm";
  {
    std::ofstream out(pgm, std::ios::binary);
    out << "P5\n# a comment 9 9\n 640 # another\n480\n255\n";
  }
  EXPECT_EQ(ImageSizeFromHeader(pgm), cv::Size(640, 480));
  fs::remove(pgm);
}

TEST(ReadGrayImage, RefusesAPngHeaderClaimingMoreThanTheLimit) {
  // A real PNG, then its IHDR width patched to 100000 (the CRC is not checked first).
  const std::string path = Encoded(".png", cv::Mat(8192, 1, CV_8UC1, cv::Scalar(0)));
  {
    std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(16);
    const char width[4] = {0, 1, static_cast<char>(0x86), static_cast<char>(0xA0)};  // 100000
    file.write(width, 4);
  }
  EXPECT_EQ(ImageSizeFromHeader(path), cv::Size(100000, 8192));
  try {
    ReadGrayImage(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": the header claims 100000x8192 px, more than the "
                                            "limit of 67108864 px");
  }
  fs::remove(path);
}

TEST(ReadGrayImage, RefusesABmpHeaderClaimingMoreThanTheLimit) {
  // A real BMP, then its header's width and height (little-endian, at bytes 18 and 22)
  // patched to 9000 x 9000: over our limit, under OpenCV's default one (2^30 px).
  const std::string path = Encoded(".bmp", cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)));
  {
    std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
    const char size[4] = {static_cast<char>(0x28), static_cast<char>(0x23), 0, 0};  // 9000
    file.seekp(18);
    file.write(size, 4);
    file.write(size, 4);
  }
  try {
    ReadGrayImage(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": the header claims 9000x9000 px, more than the limit of 67108864 px");
  }
  fs::remove(path);
}

TEST(ReadGrayImage, KeepsWhatOtherThreadsWriteToStderrDuringParallelDecodes) {
  cv::Mat image(600, 800, CV_8UC1);
  cv::randu(image, 0, 256);  // noise: a slow decode
  const std::string path = Encoded("_noise.png", image);
  constexpr int kLines = 100;
  testing::internal::CaptureStderr();
  std::atomic<bool> done = false;
  std::vector<std::thread> decoders;
  for (int t = 0; t < 2; ++t) {
    decoders.emplace_back([&] {
      while (!done) EXPECT_EQ(cv::norm(ReadGrayImage(path), image, cv::NORM_INF), 0);
    });
  }
  std::string expected;
  for (int i = 0; i < kLines; ++i) {
    const std::string line = "line " + std::to_string(i) + "\n";
    std::fputs(line.c_str(), stderr);
    expected += line;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  done = true;
  for (std::thread& decoder : decoders) decoder.join();
  EXPECT_EQ(testing::internal::GetCapturedStderr(), expected);
  fs::remove(path);
}

}  // namespace
}  // namespace drogue
