#include "drogue/center/circle_fit_3d.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <memory>
#include <optional>
#include <utility>

#include "drogue/util/error.h"

namespace drogue {
namespace {

// Residual of one edge point for the circle (center C, plane normal n = (tilt_x, tilt_y, 1),
// radius r): the in-plane distance of the ray's plane crossing from the circle, scaled to
// pixels by f / Z. Derivatives by hand (the residual is evaluated millions of times a
// second): with w = C - O, t = n.w / n.d, q = t d - w, s = |q|, Z = O_z + t d_z, residual
// (s - r) f / Z; dt/dC = n / n.d, dt/dtilt_j = (w_j - t d_j) / n.d, ds = q.(d dt - dw) / s.
class CircleEdgeResidual : public ceres::SizedCostFunction<1, 3, 2, 1> {
 public:
  CircleEdgeResidual(const cv::Vec3d& origin, const cv::Vec3d& ray, double focal_px)
      : origin_(origin), ray_(ray), focal_px_(focal_px) {}

  // The point where the ray crosses the circle's plane (center, tilt), mm.
  cv::Vec3d PlanePoint(const double* center, const double* tilt) const {
    const cv::Vec3d n(tilt[0], tilt[1], 1);
    const cv::Vec3d w = cv::Vec3d(center[0], center[1], center[2]) - origin_;
    return origin_ + n.dot(w) / n.dot(ray_) * ray_;
  }

  // The residual at (center, tilt, radius), and into each non-null jacobian its derivative.
  double Residual(const double* center, const double* tilt, const double* radius,
                  double* d_center = nullptr, double* d_tilt = nullptr,
                  double* d_radius = nullptr) const {
    const cv::Vec3d n(tilt[0], tilt[1], 1);
    const cv::Vec3d w = cv::Vec3d(center[0], center[1], center[2]) - origin_;
    const double den = n.dot(ray_);
    const double t = n.dot(w) / den;
    const cv::Vec3d q = t * ray_ - w;
    const double s = std::sqrt(q.dot(q));
    const double z = origin_[2] + t * ray_[2];
    const double k = focal_px_ / z;
    const double residual = (s - radius[0]) * k;
    // d residual = (k q.d / s - residual d_z / Z) dt - k q.dw / s.
    const double per_t = k * q.dot(ray_) / s - residual * ray_[2] / z;
    if (d_center) {
      for (int i = 0; i < 3; ++i) d_center[i] = per_t * n[i] / den - k * q[i] / s;
    }
    if (d_tilt) {
      for (int j = 0; j < 2; ++j) d_tilt[j] = per_t * (w[j] - t * ray_[j]) / den;
    }
    if (d_radius) d_radius[0] = -k;
    return residual;
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    residuals[0] = jacobians ? Residual(parameters[0], parameters[1], parameters[2],
                                        jacobians[0], jacobians[1], jacobians[2])
                             : Residual(parameters[0], parameters[1], parameters[2]);
    return std::isfinite(residuals[0]);
  }

 private:
  cv::Vec3d origin_, ray_;
  double focal_px_;
};

// The offset of the circle's center from the line through `point` along the circle's
// normal, (C - point) x n / |n| (mm, its three components), times `weight_per_mm`.
struct OnAxisResidual {
  OnAxisResidual(const cv::Vec3d& point, double weight_per_mm)
      : point_(point), weight_per_mm_(weight_per_mm) {}

  template <typename T>
  bool operator()(const T* center, const T* tilt, T* residual) const {
    const T n[3] = {tilt[0], tilt[1], T(1)};
    const T scale = T(weight_per_mm_) / ceres::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const T d[3] = {center[0] - point_[0], center[1] - point_[1], center[2] - point_[2]};
    residual[0] = (d[1] * n[2] - d[2] * n[1]) * scale;
    residual[1] = (d[2] * n[0] - d[0] * n[2]) * scale;
    residual[2] = (d[0] * n[1] - d[1] * n[0]) * scale;
    return true;
  }

  cv::Vec3d point_;
  double weight_per_mm_;
};

// The problem of FitCircle3d: its parameters, one residual per edge point and its block.
struct CircleProblem {
  std::array<double, 3> center;
  std::array<double, 2> tilt = {0, 0};
  double radius = 0;
  // The cost functions, declared before `problem`, which refers to them (and does not own
  // them): they outlive their blocks, also those removed as outliers.
  std::vector<std::unique_ptr<CircleEdgeResidual>> residuals;
  std::unique_ptr<ceres::CostFunction> on_axis;  // with an axis point
  ceres::Problem problem{ProblemOptions()};
  std::vector<ceres::ResidualBlockId> blocks;

  static ceres::Problem::Options ProblemOptions() {
    ceres::Problem::Options options;
    options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return options;
  }
};

void AddEdgePoints(const Rectification& rect, const std::vector<cv::Point2d>& points_px,
                   const cv::Vec3d& origin, double huber_px, CircleProblem& p) {
  for (const cv::Point2d& q : points_px) {
    const cv::Vec3d ray((q.x - rect.cx_px) / rect.focal_px, (q.y - rect.cy_px) / rect.focal_px, 1);
    p.residuals.push_back(std::make_unique<CircleEdgeResidual>(origin, ray, rect.focal_px));
    p.blocks.push_back(p.problem.AddResidualBlock(p.residuals.back().get(),
                                                  new ceres::HuberLoss(huber_px), p.center.data(),
                                                  p.tilt.data(), &p.radius));
  }
}

// Solves `p`; points the Huber loss only down-weights would still pull the circle, so after a
// fit those beyond max(2 Huber scales, 4.5 median residuals) leave the problem and it is
// solved again. The inliers' count and sum of squared residuals; converged is false when a
// solve does not converge.
struct InlierFit {
  bool converged = false;
  int num_points = 0;
  double sum_squares = 0;
  std::vector<bool> inlier;  // per residual, in the order they were added
};

InlierFit SolveWithoutOutliers(const CircleFit3dOptions& options, CircleProblem& p) {
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = 100;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.logging_type = ceres::SILENT;
  constexpr int kOutlierRounds = 2;
  std::vector<bool> inlier(p.residuals.size(), true);
  InlierFit fit;
  for (int round = 0;; ++round) {
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &p.problem, &summary);
    if (summary.termination_type != ceres::CONVERGENCE) return fit;
    std::vector<double> abs_residuals;
    for (const auto& residual : p.residuals)
      abs_residuals.push_back(std::abs(residual->Residual(p.center.data(), p.tilt.data(), &p.radius)));
    std::vector<double> sorted;
    for (size_t i = 0; i < p.residuals.size(); ++i) {
      if (inlier[i]) sorted.push_back(abs_residuals[i]);
    }
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double max_residual = std::max(2 * options.huber_px, 4.5 * sorted[sorted.size() / 2]);
    bool changed = false;
    fit.sum_squares = 0;
    fit.num_points = 0;
    for (size_t i = 0; i < p.residuals.size(); ++i) {
      if (inlier[i] && (abs_residuals[i] > max_residual) && round < kOutlierRounds) {
        p.problem.RemoveResidualBlock(p.blocks[i]);
        inlier[i] = false;
        changed = true;
      }
      if (inlier[i]) {
        fit.sum_squares += abs_residuals[i] * abs_residuals[i];
        ++fit.num_points;
      }
    }
    if (!changed || fit.num_points < 12) break;
  }
  fit.inlier = std::move(inlier);
  fit.converged = true;
  return fit;
}

// Sets out.residual_correlation and out.vertical_disagreement_px from the solved `p`'s
// inliers, the first `num_left` residuals the left image's. Per image, with the inliers'
// residuals r_i at the angles a_i of their plane points about the center (r_i > 0 outside
// the circle): the power at harmonic k, |sum r_i exp(-i k a_i)|^2 / n, over the variance
// sum r_i^2 / n; and the offset 2 / n sum r_i u_i of the image's points, u_i the unit vector
// from the center to the plane point (a shift d of every point gives r_i = d.u_i).
void SetResidualShape(const CircleProblem& p, const InlierFit& fit, size_t num_left,
                      CircleFit3d& out) {
  constexpr int kLowestHarmonic = 3, kHighestHarmonic = 6;
  const cv::Vec3d n = out.normal_rect;
  const cv::Vec3d e1 =
      cv::normalize(n.cross(std::abs(n[0]) < 0.9 ? cv::Vec3d(1, 0, 0) : cv::Vec3d(0, 1, 0)));
  const cv::Vec3d e2 = n.cross(e1);
  double ratio_sum = 0;
  int images_with_spectrum = 0;
  double vertical_offset_px[2] = {0, 0};
  for (int image = 0; image < 2; ++image) {
    std::vector<double> angles, residuals;
    cv::Vec3d offset(0, 0, 0);
    for (size_t i = image ? num_left : 0; i < (image ? p.residuals.size() : num_left); ++i) {
      if (!fit.inlier[i]) continue;
      const cv::Vec3d u =
          cv::normalize(p.residuals[i]->PlanePoint(p.center.data(), p.tilt.data()) -
                        out.center_rect_mm);
      const double r = p.residuals[i]->Residual(p.center.data(), p.tilt.data(), &p.radius);
      angles.push_back(std::atan2(u.dot(e2), u.dot(e1)));
      residuals.push_back(r);
      offset += r * u;
    }
    const double count = static_cast<double>(residuals.size());
    if (residuals.empty()) continue;
    vertical_offset_px[image] = 2 * offset[1] / count;
    double variance = 0;
    for (double r : residuals) variance += r * r / count;
    // A harmonic needs more points than twice its order to be measured.
    if (residuals.size() <= 2 * kHighestHarmonic || !(variance > 0)) continue;
    double power = 0;
    for (int k = kLowestHarmonic; k <= kHighestHarmonic; ++k) {
      std::complex<double> sum = 0;
      for (size_t i = 0; i < residuals.size(); ++i)
        sum += residuals[i] * std::polar(1.0, -k * angles[i]);
      power += std::norm(sum) / count;
    }
    ratio_sum += power / (kHighestHarmonic - kLowestHarmonic + 1) / variance;
    ++images_with_spectrum;
  }
  out.residual_correlation =
      images_with_spectrum ? std::max(1.0, ratio_sum / images_with_spectrum) : 1.0;
  out.vertical_disagreement_px = vertical_offset_px[0] - vertical_offset_px[1];
}

// Sets out.center_covariance_mm2 and out.normal_sigma_deg from Ceres's covariance of the
// solved `p` scaled by `residual_variance`; false when there is none.
bool SetCovariance(double residual_variance, CircleProblem& p, CircleFit3d& out) {
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.null_space_rank = -1;
  ceres::Covariance covariance(covariance_options);
  const std::vector<std::pair<const double*, const double*>> blocks_wanted = {
      {p.center.data(), p.center.data()}, {p.tilt.data(), p.tilt.data()}};
  double c[9], t[4];
  if (!covariance.Compute(blocks_wanted, &p.problem) ||
      !covariance.GetCovarianceBlock(p.center.data(), p.center.data(), c) ||
      !covariance.GetCovarianceBlock(p.tilt.data(), p.tilt.data(), t)) {
    return false;
  }
  out.center_covariance_mm2 = cv::Matx33d(c) * residual_variance;
  // The normal n = v / |v|, v = (tilt_x, tilt_y, 1): dn = (I - n n^T) / |v| dv; its largest
  // variance is the worst direction's squared angle.
  const cv::Vec3d v(p.tilt[0], p.tilt[1], 1);
  const cv::Matx33d projector = (cv::Matx33d::eye() - out.normal_rect * out.normal_rect.t()) *
                                (1 / cv::norm(v));
  const cv::Matx32d d_normal_d_tilt(projector(0, 0), projector(0, 1), projector(1, 0),
                                    projector(1, 1), projector(2, 0), projector(2, 1));
  const cv::Matx33d normal_covariance =
      d_normal_d_tilt * cv::Matx22d(t) * d_normal_d_tilt.t() * residual_variance;
  cv::Vec3d eigenvalues;
  cv::eigen(normal_covariance, eigenvalues);
  out.normal_sigma_deg = std::sqrt(std::max(0.0, eigenvalues[0])) * 180 / CV_PI;
  return true;
}

}  // namespace

void CircleFit3dOptions::Check() const {
  CheckInput(std::isfinite(huber_px) && huber_px > 0, "circle fit: huber_px must be positive");
  CheckInput(std::isfinite(parameter_tolerance) && parameter_tolerance > 0,
             "circle fit: parameter_tolerance must be positive");
  CheckInput(std::isfinite(on_axis_weight) && on_axis_weight > 0,
             "circle fit: on_axis_weight must be positive");
}

CircleFit3d FitCircle3d(const CircleFit3dOptions& options, const Rectification& rect,
                        const std::vector<cv::Point2d>& left_px,
                        const std::vector<cv::Point2d>& right_px,
                        const cv::Vec3d& initial_center_rect_mm, double initial_radius_mm,
                        const std::optional<cv::Vec3d>& axis_point_rect_mm) {
  options.Check();
  CircleFit3d out;
  CircleProblem p;
  p.center = {initial_center_rect_mm[0], initial_center_rect_mm[1], initial_center_rect_mm[2]};
  p.radius = initial_radius_mm;
  AddEdgePoints(rect, left_px, cv::Vec3d(0, 0, 0), options.huber_px, p);
  AddEdgePoints(rect, right_px, cv::Vec3d(rect.baseline_mm, 0, 0), options.huber_px, p);
  if (p.residuals.size() < 12) {
    out.message = "too few edge points for a 3D circle";
    return out;
  }
  if (axis_point_rect_mm) {
    // In pixels at the point's depth, times on_axis_weight: stiff against the edges.
    p.on_axis = std::make_unique<ceres::AutoDiffCostFunction<OnAxisResidual, 3, 3, 2>>(
        new OnAxisResidual(*axis_point_rect_mm,
                           options.on_axis_weight * rect.focal_px / (*axis_point_rect_mm)[2]));
    p.problem.AddResidualBlock(p.on_axis.get(), nullptr, p.center.data(), p.tilt.data());
  }
  const InlierFit fit = SolveWithoutOutliers(options, p);
  if (!fit.converged) {
    out.message = "3D circle fit did not converge";
    return out;
  }
  if (fit.num_points < 12) {
    out.message = "too few inlier edge points for a 3D circle";
    return out;
  }
  out.num_inliers = fit.num_points;
  out.rms_px = std::sqrt(fit.sum_squares / fit.num_points);
  out.center_rect_mm = {p.center[0], p.center[1], p.center[2]};
  out.normal_rect = cv::normalize(cv::Vec3d(p.tilt[0], p.tilt[1], 1));
  out.radius_mm = p.radius;
  if (!std::isfinite(out.rms_px) || !(p.center[2] > 0) || !(p.radius > 0)) {
    out.message = "3D circle fit gave no finite circle in front of the cameras";
    return out;
  }
  SetResidualShape(p, fit, left_px.size(), out);
  if (!SetCovariance(out.residual_correlation * fit.sum_squares / std::max(1, fit.num_points - 6),
                     p, out)) {
    out.message = "3D circle fit has no covariance";
    return out;
  }
  out.success = true;
  out.message = "ok";
  return out;
}

std::vector<cv::Vec3d> CirclePoints(const CircleFit3d& circle, int count) {
  const cv::Vec3d n = circle.normal_rect;
  const cv::Vec3d e1 =
      cv::normalize(n.cross(std::abs(n[0]) < 0.9 ? cv::Vec3d(1, 0, 0) : cv::Vec3d(0, 1, 0)));
  const cv::Vec3d e2 = n.cross(e1);
  std::vector<cv::Vec3d> points;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * CV_PI * i / count;
    points.push_back(circle.center_rect_mm +
                     circle.radius_mm * (std::cos(a) * e1 + std::sin(a) * e2));
  }
  return points;
}

cv::Point2d ProjectRectified(const Rectification& rect, const cv::Vec3d& origin_rect_mm,
                             const cv::Vec3d& point_rect_mm) {
  const cv::Vec3d p = point_rect_mm - origin_rect_mm;
  return {rect.focal_px * p[0] / p[2] + rect.cx_px, rect.focal_px * p[1] / p[2] + rect.cy_px};
}

}  // namespace drogue
