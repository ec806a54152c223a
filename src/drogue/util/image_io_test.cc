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
  const std::string bmp = Encoded(".bmp", image);
  EXPECT_FALSE(ImageSizeFromHeader(bmp).has_value());  // left to the decoder
  fs::remove(bmp);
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
