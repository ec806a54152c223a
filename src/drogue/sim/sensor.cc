#include "drogue/sim/sensor.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// Rows drawn from one generator; fixed, so the noise does not depend on the thread count.
constexpr int kRowsPerBlock = 32;

enum class NoiseSource : std::uint64_t { kShot = 1, kRead = 2 };

std::uint64_t Mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ULL;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebULL;
  return h ^ (h >> 31);
}

cv::RNG Generator(std::uint64_t seed, int frame, Camera camera, NoiseSource source, int block) {
  std::uint64_t h = Mix(0x5eed, seed);
  h = Mix(h, static_cast<std::uint64_t>(frame));
  h = Mix(h, static_cast<std::uint64_t>(camera));
  h = Mix(h, static_cast<std::uint64_t>(source));
  h = Mix(h, static_cast<std::uint64_t>(block));
  return cv::RNG(h);
}

}  // namespace

void SensorOptions::Check() const {
  CheckInput(blur_sigma_px >= 0 && std::isfinite(blur_sigma_px),
             "sensor: blur_sigma_px must be >= 0");
  CheckInput(gain_left > 0 && std::isfinite(gain_left), "sensor: gain_left must be positive");
  CheckInput(gain_right > 0 && std::isfinite(gain_right), "sensor: gain_right must be positive");
  CheckInput(read_noise_gray >= 0 && std::isfinite(read_noise_gray),
             "sensor: read_noise_gray must be >= 0");
  CheckInput(shot_noise_gray >= 0 && std::isfinite(shot_noise_gray),
             "sensor: shot_noise_gray must be >= 0");
}

cv::Mat ApplySensor(const SensorOptions& options, const cv::Mat& radiance, Camera camera,
                    std::uint64_t seed, int frame) {
  options.Check();
  CheckInput(radiance.type() == CV_32FC1 && !radiance.empty(),
             "sensor: radiance must be a non-empty CV_32FC1 image");
  cv::Mat image;
  if (!options.enabled) {
    radiance.convertTo(image, CV_8U);
    return image;
  }
  cv::Mat signal = radiance.clone();
  if (options.blur_sigma_px > 0) {
    cv::GaussianBlur(signal, signal, cv::Size(0, 0), options.blur_sigma_px, 0,
                     cv::BORDER_REFLECT);
  }
  signal *= camera == Camera::kLeft ? options.gain_left : options.gain_right;
  const int num_blocks = (signal.rows + kRowsPerBlock - 1) / kRowsPerBlock;
  cv::parallel_for_(cv::Range(0, num_blocks), [&](const cv::Range& blocks) {
    for (int block = blocks.start; block < blocks.end; ++block) {
      cv::Mat rows = signal.rowRange(block * kRowsPerBlock,
                                     std::min(signal.rows, (block + 1) * kRowsPerBlock));
      cv::Mat normal(rows.size(), CV_32F);
      if (options.shot_noise_gray > 0) {
        Generator(seed, frame, camera, NoiseSource::kShot, block)
            .fill(normal, cv::RNG::NORMAL, 0.0, 1.0);
        cv::Mat sigma;
        cv::max(rows, 0.0, sigma);
        cv::sqrt(sigma * options.shot_noise_gray, sigma);
        rows += sigma.mul(normal);
      }
      if (options.read_noise_gray > 0) {
        Generator(seed, frame, camera, NoiseSource::kRead, block)
            .fill(normal, cv::RNG::NORMAL, 0.0, options.read_noise_gray);
        rows += normal;
      }
    }
  });
  signal.convertTo(image, CV_8U);  // rounds and clips to 0..255
  return image;
}

}  // namespace drogue
