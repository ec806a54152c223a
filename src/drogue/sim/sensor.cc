#include "drogue/sim/sensor.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgcodecs.hpp>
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
  CheckInput(exposure_ms >= 0 && exposure_ms <= 100, "sensor: exposure_ms must be in [0, 100]");
  CheckInput(exposure_subframes >= 3 && exposure_subframes <= 15 && exposure_subframes % 2 == 1,
             "sensor: exposure_subframes must be odd and in [3, 15]");
  CheckInput(focus_distance_mm >= 0 && std::isfinite(focus_distance_mm),
             "sensor: focus_distance_mm must be >= 0");
  CheckInput(aperture_mm > 0 && aperture_mm <= 100, "sensor: aperture_mm must be in (0, 100]");
  CheckInput(vignetting >= 0 && vignetting < 1, "sensor: vignetting must be in [0, 1)");
  CheckInput(jpeg_quality >= 0 && jpeg_quality <= 100, "sensor: jpeg_quality must be in [0, 100]");
}

namespace {

// Largest defocus disc diameter rendered, px: beyond it the blur is capped.
constexpr int kMaxDefocusPx = 25;

// `signal` blurred by a disc of diameter `k` px (anti-aliased edge); k <= 1: unchanged.
cv::Mat DiscBlur(const cv::Mat& signal, int k) {
  if (k <= 1) return signal;
  const int half = k / 2 + 1;
  cv::Mat kernel(2 * half + 1, 2 * half + 1, CV_32F);
  for (int y = -half; y <= half; ++y) {
    for (int x = -half; x <= half; ++x) {
      kernel.at<float>(y + half, x + half) =
          std::clamp(static_cast<float>(k / 2.0 - std::hypot(x, y) + 0.5), 0.0f, 1.0f);
    }
  }
  kernel /= cv::sum(kernel)[0];
  cv::Mat blurred;
  cv::filter2D(signal, blurred, CV_32F, kernel, {-1, -1}, 0, cv::BORDER_REFLECT);
  return blurred;
}

// The defocus of sensor.h: per pixel, the image blurred by its disc of confusion, the two
// nearest whole diameters interpolated; only the diameters some pixel needs are computed.
cv::Mat Defocus(const cv::Mat& signal, const cv::Mat& inverse_depth, double focal_px,
                const SensorOptions& options) {
  cv::Mat diameter = cv::abs(inverse_depth - 1 / options.focus_distance_mm);
  diameter *= focal_px * options.aperture_mm;
  cv::min(diameter, kMaxDefocusPx, diameter);
  std::vector<bool> needed(kMaxDefocusPx + 2, false);
  for (int v = 0; v < signal.rows; ++v) {
    const float* c = diameter.ptr<float>(v);
    for (int u = 0; u < signal.cols; ++u) needed[static_cast<int>(c[u])] = needed[static_cast<int>(c[u]) + 1] = true;
  }
  cv::Mat out = cv::Mat::zeros(signal.size(), CV_32F);
  for (int k = 0; k <= kMaxDefocusPx + 1; ++k) {
    if (!needed[k]) continue;
    const cv::Mat level = DiscBlur(signal, k);
    for (int v = 0; v < signal.rows; ++v) {
      const float* c = diameter.ptr<float>(v);
      const float* l = level.ptr<float>(v);
      float* o = out.ptr<float>(v);
      for (int u = 0; u < signal.cols; ++u) {
        const int floor = static_cast<int>(c[u]);
        const float w = c[u] - floor;
        if (floor == k) o[u] += (1 - w) * l[u];
        if (floor + 1 == k) o[u] += w * l[u];
      }
    }
  }
  return out;
}

// The gain map of the vignetting: 1 - vignetting * (r / r_corner)^2 from the image center.
cv::Mat VignettingGain(cv::Size size, double vignetting) {
  cv::Mat gain(size, CV_32F);
  const double cx = (size.width - 1) / 2.0, cy = (size.height - 1) / 2.0;
  const double corner2 = cx * cx + cy * cy;
  for (int v = 0; v < size.height; ++v) {
    float* g = gain.ptr<float>(v);
    for (int u = 0; u < size.width; ++u) {
      g[u] = static_cast<float>(1 - vignetting * ((u - cx) * (u - cx) + (v - cy) * (v - cy)) / corner2);
    }
  }
  return gain;
}

}  // namespace

cv::Mat ApplySensor(const SensorOptions& options, const cv::Mat& radiance, Camera camera,
                    std::uint64_t seed, int frame, const cv::Mat& inverse_depth,
                    double focal_px) {
  options.Check();
  CheckInput(radiance.type() == CV_32FC1 && !radiance.empty(),
             "sensor: radiance must be a non-empty CV_32FC1 image");
  cv::Mat image;
  if (!options.enabled) {
    radiance.convertTo(image, CV_8U);
    return image;
  }
  cv::Mat signal = radiance.clone();
  if (options.focus_distance_mm > 0) {
    CheckInput(inverse_depth.type() == CV_32FC1 && inverse_depth.size() == radiance.size() &&
                   focal_px > 0,
               "sensor: defocus needs the inverse depth image and the focal length");
    signal = Defocus(signal, inverse_depth, focal_px, options);
  }
  if (options.blur_sigma_px > 0) {
    cv::GaussianBlur(signal, signal, cv::Size(0, 0), options.blur_sigma_px, 0,
                     cv::BORDER_REFLECT);
  }
  if (options.vignetting > 0) signal = signal.mul(VignettingGain(signal.size(), options.vignetting));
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
  if (options.jpeg_quality > 0) {
    std::vector<unsigned char> bytes;
    cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality});
    image = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  }
  return image;
}

}  // namespace drogue
