// The stereo-model's image measurements (its steps 1 and 2, stereo_model.h): the coupling's
// dark hole and the drogue's outline in one rectified ROI, each as an ellipse fitted to
// sub-pixel edge points found on rays, with the points it kept.
//
// - Dark blobs: local maxima of the center-surround contrast G(3 sigma) * roi - G(sigma) * roi
//   in the ROI's central part (a dark disc on a brighter surround scores higher than a dark
//   band, which is dark around it too), sigma a fraction of the ROI's smaller side, nearest
//   to the ROI's center first (the coupling is at the drogue's center; a canopy's dark
//   panels can contrast more than a small hole).
// - The hole from a guess: on each ray from the guess the first dark-to-bright edge walking
//   outwards that is strong enough (absolutely, and relative to the ray's strongest such
//   edge), or where those first edges disagree (a lit part of the bore, a glint), a later
//   one on the ellipse most rays support (RANSAC); an ellipse with outlier rejection
//   (ellipse.h); its center the next guess.
// - The outline: on rays from the ROI center, the strong edge nearest to an expected ellipse,
//   first the one inscribed in the box around the drogue (background edges lie beyond the
//   outline, the rim's band edges inside it), then the last fit's, from its center.
// Pixels are those of the ROI image given.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drogue/center/ellipse.h"
#include "drogue/center/subpixel_edges.h"

namespace drogue {

struct HoleFindingOptions {
  // A dark blob must be this much darker than its surround (center-surround contrast), gray
  // levels.
  double min_blob_contrast = 15;
  // The this many blobs nearest the ROI's center are tried; the one an ellipse fits best is
  // the hole, count.
  int max_blob_candidates = 16;
  // "Fits best": the most edge points within this distance of the blob's ellipse, px; also
  // the farthest an edge may lie from an ellipse to support it in the hole's RANSAC. A
  // circle's edges lie within a few tenths of a pixel of its ellipse, a dark panel's or
  // shadow's corners do not.
  double blob_fit_distance_px = 1.0;
  // Sigma of the Gaussian blur that finds the dark blob, fraction of the ROI's smaller side.
  double blob_blur_fraction = 1.0 / 40;
  // The blob is searched in this central part of the ROI, fraction of each side.
  double blob_search_fraction = 0.6;
  // Rays of the hole's and the outline's edge search, count, evenly spaced in angle.
  int num_rays = 90;
  // Rays of the hole's edge search start at this distance from the guess, px ...
  double hole_min_radius_px = 2;
  // ... and end at this fraction of the ROI's smaller half-side.
  double hole_max_radius_fraction = 0.3;
  // Guess -> rays -> ellipse -> guess rounds per image, count.
  int hole_iterations = 3;
  // An edge must be at least this strong, gray levels per pixel ...
  double min_edge_strength = 5;
  // ... and at least this fraction of the ray's strongest edge (the hole's: of the same
  // polarity), ratio.
  double min_relative_strength = 0.3;
  // The outline's search near a given ellipse (FitOutlineEllipse's near_px) takes edges
  // down to this fraction of the ray's strongest: it picks them by nearness, and a drogue's
  // outline can be weaker than its own inner rings' edges (a light band on a mid-gray
  // background), ratio.
  double near_min_relative_strength = 0.15;
  // Gaussian smoothing of the ray profiles before differentiating, px.
  double edge_smoothing_px = 1.0;
  // Whether FitHoleEllipseAtBestBlob scores the blobs with the robust edge selection
  // (ransac_iterations) instead of their first edges: a lit part of the bore puts the hole's
  // first edges on two curves, while a robust selection also fits an irregular dark spot.
  bool robust_blob_scores = false;
  // Where the hole's edges lie on their gradient peaks (subpixel_edges.h).
  EdgePosition hole_edge_position = EdgePosition::kGradientPeak;
  // An edge of the hole whose gradient peak is wider at half maximum than this times the
  // median of the hole's is two steps the blur merged (SharperFlankEdges), ratio.
  double max_edge_width_ratio = 1.3;
  // Ellipse fits (hole and outline) and their outlier rejection.
  EllipseFitOptions ellipse;
  // Random samples of the robust edge selection of the hole and of the outline's first
  // round, at most (0 = the first edges), count: a lit part of the bore or a glint in it puts
  // a cluster of the hole's first edges off the rim, and background or texture edges take
  // the outline's nearest edges off it where the expected ellipse is a few pixels off.
  int ransac_iterations = 100;
  // An ellipse with fewer inliers than this share of the rays is not found, ratio.
  double min_inlier_fraction = 0.5;
  // The outline is searched near the ellipse inscribed in the ROI scaled by each of these
  // (the box around the drogue plus the pipeline's compensation margin; a box from the
  // detector or KCF is a few to 25 percent off the drogue's size), ratios ...
  std::vector<double> outline_box_fractions = {0.6, 0.7, 0.8, 0.92, 1.05};
  // ... on rays from the ROI center, between these fractions of the ROI's smaller / larger
  // half-side.
  double outline_min_radius_fraction = 0.5;
  double outline_max_radius_fraction = 1.15;

  void Check() const;
};

struct DarkBlob {
  cv::Point2d center_px;
  double contrast = 0;  // center-surround, gray levels
};

// The dark blobs of `roi`, the nearest to its center first, at most max_blob_candidates. Computed on an
// area-reduced copy (util/image.h), as good at this blur and much faster.
std::vector<DarkBlob> FindDarkBlobs(const HoleFindingOptions& options, const cv::Mat& roi);

// An ellipse and the edge points it kept (within its final outlier threshold).
struct ImageEllipse {
  bool success = false;
  std::string message;
  EllipseFitResult ellipse;
  std::vector<cv::Point2d> inliers_px;
};

// How far the hole's rays reach from a guess in an ROI of `roi_size`, px.
double HoleMaxRadiusPx(const HoleFindingOptions& options, cv::Size roi_size);

// Whether `e` kept at least min_inlier_fraction of the rays.
bool HasEnoughInliers(const HoleFindingOptions& options, const ImageEllipse& e);

// How much the edge's blur width depends on its direction around `e` (0: the same all
// round), ratio: on the line from e's center through each inlier, the edge's width w =
// its gradient peak's width at half maximum (HalfMaximumCrossings: 2.355 sigma for a Gaussian
// blur, about the blur's length for a motion's box; glints and shading, which change the
// step's contrast, leave it alone), and w^2 fitted by
// a + b cos 2t + c sin 2t over the direction t; the result is sqrt(b^2 + c^2) / a. Defocus
// and perspective blur an edge alike in every direction, motion blur only along the
// motion, and it stretches the ellipse along it too, so the ellipse's shape is no longer
// the circle's tilt.
double EdgeBlurAnisotropy(const HoleFindingOptions& options, const cv::Mat& image,
                          const ImageEllipse& e);

// `e`'s inliers with each edge wider than max_edge_width_ratio times their median width (its
// gradient's half-maximum width on the line from e's center through it) placed half that
// median width from its sharper flank's half-maximum crossing, and how many were moved.
// Such an edge is two steps that the blur merged, a lit strip of the bore's wall inside the
// rim or a glint on the face beside it, and its gradient peak lies between them; the rim's
// step is the one whose flank is as steep as a single blurred step's.
struct FlankEdges {
  std::vector<cv::Point2d> points_px;
  int moved = 0;
};
FlankEdges SharperFlankEdges(const HoleFindingOptions& options, const cv::Mat& image,
                             const ImageEllipse& e);

// The hole from `guess_px`: hole_iterations rounds of rays and ellipse.
ImageEllipse FitHoleEllipse(const HoleFindingOptions& options, const cv::Mat& image,
                            cv::Point2d guess_px, double max_radius_px);

// The hole among `blobs`: the blob whose ellipse after one round (from its first edges, or
// with the robust edge selection if robust_blob_scores) has the most edge points within
// blob_fit_distance_px (in the blobs' order, stopping at one with 90% of the rays), then its
// remaining rounds.
ImageEllipse FitHoleEllipseAtBestBlob(const HoleFindingOptions& options, const cv::Mat& image,
                                      const std::vector<DarkBlob>& blobs, double max_radius_px);

// The outline on rays from `origin_px`, expected near the ellipse inscribed in the box of
// `roi_size` around it scaled by one of outline_box_fractions; three rounds. The first picks
// each ray's edge robustly (the random samples of ransac_iterations) at each fraction,
// largest first, and keeps the first selection that min_inlier_fraction of the rays support
// (the drogue's outermost closed edge: concentric edges inside it are as well supported),
// else the best supported; the others take the edges nearest the last round's ellipse. With
// `near_px` (the other image's outline where it would lie in this one, or a predicted one)
// the first round selects near it alone, so that both images measure the same edge, and
// there are two rounds: it is a few pixels off at most. Edges weaker than
// min_relative_strength (near_px: near_min_relative_strength) of their ray's strongest are
// not candidates: the outline against the background is among a ray's strongest, the
// texture of the drogue and the background mostly not. Rays end 3 px inside the image, where the replicated border would make an edge
// of its own. Fails with fewer inliers than min_inlier_fraction of num_rays.
ImageEllipse FitOutlineEllipse(const HoleFindingOptions& options, const cv::Mat& image,
                               cv::Point2d origin_px, cv::Size roi_size,
                               const std::optional<EllipseFitResult>& near_px = std::nullopt);

}  // namespace drogue
