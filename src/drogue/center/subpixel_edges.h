// Sub-pixel edges along a line of an image: the gradient tool of the paper's stage 3
// (section 2.3: the ring's edges are where the gradient magnitude peaks) and of the ellipse
// baseline. Pixel convention of drogue/camera/stereo_rig.h: integer coordinates are pixel
// centers.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace drogue {

// Gray values sampled at equal steps along a segment.
struct LineProfile {
  cv::Point2d from_px;                  // first sample, image pixels
  cv::Point2d direction = {1, 0};       // unit vector from `from_px` towards the segment's end
  double step_px = 1;                   // spacing of the samples, pixels
  std::vector<double> values;           // gray levels, values[i] at from_px + i * step_px * direction

  // Image point at `position_px` along the line (0 = from_px).
  cv::Point2d PointAt(double position_px) const { return from_px + position_px * direction; }
};

// Samples `gray` (one channel, CV_8U, CV_32F or CV_64F) with bilinear interpolation from
// `from_px` to `to_px` (included when the length is a multiple of the step) every `step_px`.
// Points outside the image take the nearest border pixel's value. Throws InputError on an
// empty or multi-channel image, a non-positive step or a zero-length segment.
LineProfile SampleLine(const cv::Mat& gray, cv::Point2d from_px, cv::Point2d to_px,
                       double step_px);

// Derivative of the profile along the line, gray levels per pixel: the profile smoothed by a
// Gaussian of `smoothing_px` (0 = none; truncated at 3 sigma, ends replicated), then central
// differences inside and 0 at both ends.
std::vector<double> GradientAlongLine(const LineProfile& profile, double smoothing_px);

// Where the positive peak of `gradient` at index `peak` falls to half its height before and
// after it, samples (linear interpolation); nullopt where not measured (the half height
// beyond the profile's ends, or past a higher value).
std::optional<std::pair<double, double>> HalfMaximumCrossings(const std::vector<double>& gradient,
                                                               int peak);

enum class EdgePolarity {
  kAny,
  kDarkToBright,  // gray level rises along the line (positive gradient)
  kBrightToDark,  // gray level falls along the line (negative gradient)
};

// Where an edge lies on its gradient peak.
enum class EdgePosition {
  // The peak's vertex (section 2.3 of the paper): exact for a symmetric blur of a step, but
  // different slopes of the profile on the two sides shift it by their difference times the
  // blur's variance over the step; on a wide flat peak (motion blur) that is pixels.
  kGradientPeak,
  // The middle of the peak's half-maximum width after the two sides' slopes are removed: a
  // baseline rising from the gradient 1.5 half-widths before the width to the gradient 1.5
  // half-widths after it, first linearly, then as the cumulative share of the peak above
  // the linear one (a kinked profile blurred as the step is). For any symmetric blur of a
  // step on such a profile, exact to a few hundredths of a pixel.
  kHalfMaximumMiddle,
};

struct SubpixelEdgeOptions {
  // Minimum gradient magnitude of an edge, gray levels per pixel.
  double min_strength = 4.0;
  // Gaussian smoothing of the profile before differentiating, pixels: trades resolution of
  // close edges for noise.
  double smoothing_px = 1.0;
  // Which edges to keep.
  EdgePolarity polarity = EdgePolarity::kAny;
  // Where on its peak an edge lies; kHalfMaximumMiddle falls back to the peak's vertex where
  // the width is not measured (the half maximum beyond the profile's ends, or past a
  // stronger peak).
  EdgePosition position = EdgePosition::kGradientPeak;
  void Check() const;
};

struct SubpixelEdge {
  double position_px = 0;     // along the line from profile.from_px, pixels
  cv::Point2d point_px;       // the same in image pixels
  EdgePolarity polarity = EdgePolarity::kDarkToBright;  // kDarkToBright or kBrightToDark
  double strength = 0;        // gradient magnitude at the refined peak, gray levels per pixel
};

// Edges of the profile, in order along the line: local maxima of |GradientAlongLine| at or
// above options.min_strength, refined to sub-pixel by fitting a Gaussian through the three
// samples around the peak (a parabola through their logarithms; exact for the Gaussian
// derivative profile of a blurred step), or a parabola through the values themselves when
// a neighbour is zero; with kHalfMaximumMiddle positioned as it says.
std::vector<SubpixelEdge> FindSubpixelEdges(const SubpixelEdgeOptions& options,
                                            const LineProfile& profile);

}  // namespace drogue
