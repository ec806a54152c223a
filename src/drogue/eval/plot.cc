#include "drogue/eval/plot.h"

#include <cstdlib>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drogue/util/error.h"

namespace drogue {

bool RunGnuplot(const std::string& dir, const std::string& name, const std::string& data,
                const std::string& script) {
  if (!GnuplotAvailable()) return false;
  std::ofstream(dir + "/" + name + ".dat") << data;
  std::ofstream(dir + "/" + name + ".gp")
      << "set terminal pngcairo size 900,600\nset output '" << name << ".png'\n"
      << script;
  const std::string command = "cd '" + dir + "' && gnuplot " + name + ".gp > /dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

bool GnuplotAvailable() {
  static const bool available = std::system("gnuplot --version > /dev/null 2>&1") == 0;
  return available;
}

bool PlotErrorVsDisplacement(const std::string& dir,
                             const std::vector<MethodDisplacement>& displacement) {
  // One data block per method (separated by two blank lines, gnuplot's `index`).
  std::string data, plot;
  for (std::size_t m = 0; m < displacement.size(); ++m) {
    data += "# " + displacement[m].method + "\n";
    for (const DisplacementBin& bin : displacement[m].bins) {
      if (!bin.rms_radial_px) continue;
      data += std::to_string((bin.low_mm + bin.high_mm) / 2) + " " +
              std::to_string(*bin.rms_radial_px) + " " + std::to_string(bin.frames) + "\n";
    }
    data += "\n\n";
    plot += std::string(m == 0 ? "plot " : ", ") + "'error_vs_displacement.dat' index " +
            std::to_string(m) + " using 1:2 with linespoints lw 2 title '" +
            displacement[m].method + "'";
  }
  return RunGnuplot(dir, "error_vs_displacement", data,
                    "set title 'Radial center error against lateral displacement'\n"
                    "set xlabel 'lateral displacement max(|X|,|Y|) from the rig axis, mm'\n"
                    "set ylabel 'radial RMS error, px'\nset logscale y\nset grid\n"
                    "set key outside right\n" + plot + "\n");
}

bool PlotBreakdown(const std::string& dir, const FactorBreakdown& breakdown) {
  // One data block per method: level, RMS (NaN: none ok, gnuplot leaves a gap), lost %.
  const std::string name = "breakdown_" + breakdown.factor.name;
  std::string data, rms_plot, lost_plot;
  for (std::size_t m = 0; m < breakdown.methods.size(); ++m) {
    const MethodCurve& curve = breakdown.methods[m];
    data += "# " + curve.method + "\n";
    for (const LevelFigures& f : curve.levels) {
      data += std::to_string(f.level) + " " +
              (f.rms_radial_px ? std::to_string(*f.rms_radial_px) : std::string("NaN")) + " " +
              std::to_string(f.lost_percent) + "\n";
    }
    data += "\n\n";
    const std::string source = std::string(m == 0 ? "plot " : ", ") + "'" + name + ".dat' index " +
                               std::to_string(m);
    rms_plot += source + " using 1:2 with linespoints lw 2 title '" + curve.method + "'";
    lost_plot += source + " using 1:3 with linespoints lw 2 title '" + curve.method + "'";
  }
  const std::vector<double>& levels = breakdown.factor.levels;
  const bool reversed = levels.size() >= 2 && levels.back() < levels.front();
  const std::string xrange = std::string("set xrange [*:*]") + (reversed ? " reverse" : "") + "\n";
  return RunGnuplot(
      dir, name, data,
      "set multiplot layout 2,1 title 'Breakdown: " + breakdown.factor.name + "'\n" +
          "set grid\nset key outside right\n" + xrange +
          "set ylabel 'radial RMS error, px'\nset logscale y\nunset xlabel\n" + rms_plot +
          "\nunset logscale y\nset ylabel 'lost, %'\nset yrange [0:100]\nset xlabel '" +
          breakdown.factor.level_name + "'\n" + lost_plot + "\nunset multiplot\n");
}

bool PlotDepthMap(const std::string& dir, const DepthMapResult& depth) {
  if (depth.depth_mm.empty()) return false;
  std::string data;
  for (int row = 0; row < depth.depth_mm.rows; ++row) {
    for (int col = 0; col < depth.depth_mm.cols; ++col) {
      const double z = depth.depth_mm.at<double>(row, col);
      data += std::to_string(col) + " " + std::to_string(row) + " " +
              (z > 0 ? std::to_string(z) : std::string("NaN")) + "\n";
    }
    data += "\n";
  }
  return RunGnuplot(dir, "depth_map", data,
                    "set title 'Depth map of the ROI (cells of " +
                        std::to_string(depth.grid_factor) +
                        " px; blank: no point)'\nset xlabel 'column, cells'\n"
                        "set ylabel 'row, cells'\nset autoscale xfix\nset autoscale yfix\nset yrange [*:*] reverse\nset size ratio -1\n"
                        "set cblabel 'depth, mm'\nset palette rgb 33,13,10\n"
                        "plot 'depth_map.dat' using 1:2:3 with image notitle\n");
}

bool PlotMidlineFit(const std::string& dir, const std::string& name, const std::string& title,
                    const MidlineFit& midline) {
  if (midline.profile_cells.empty()) return false;
  std::string data;
  for (const cv::Point2d& p : midline.profile_cells) {
    data += std::to_string(p.x) + " " + std::to_string(p.y) + "\n";
  }
  const DoubleGaussian& g = midline.fit.model;
  auto num = [](double x) { return std::to_string(x); };
  const std::string shown = midline.fit.success ? title : title + " (fit failed: " + midline.fit.message + ")";
  std::string script = "set title '" + shown + "'\nset xlabel 'position along the midline, cells'\n"
                       "set ylabel 'depth, mm (0: no point)'\nset grid\nset samples 1000\n"
                       "f(x) = " + num(g.offset) + " + " + num(g.amplitude1) + "*exp(-(x-(" +
                       num(g.mean1) + "))**2/(2*" + num(g.sigma1) + "**2)) + " +
                       num(g.amplitude2) + "*exp(-(x-(" + num(g.mean2) + "))**2/(2*" +
                       num(g.sigma2) + "**2))\n";
  std::string plot = "plot '" + name + ".dat' using 1:2 with points pt 7 ps 0.6 title 'depth samples'";
  if (midline.fit.success) {
    const RingEdges& e = midline.edges_cells;
    for (double edge : {e.e1, e.e2, e.e3, e.e4}) {
      script += "set arrow from " + num(edge) + ", graph 0 to " + num(edge) +
                ", graph 1 nohead lc rgb 'red' dt 2\n";
    }
    plot += ", f(x) with lines lw 2 title 'double Gaussian fit', NaN with lines lc rgb 'red' "
            "dt 2 title 'ring edges'";
  }
  script += plot + "\n";
  return RunGnuplot(dir, name, data, script);
}

void DrawCenterOverlay(const std::string& path, const cv::Mat& image, const cv::Rect& crop_px,
                       int scale, const cv::Point2d& truth_px,
                       const std::vector<std::pair<std::string, cv::Point2d>>& centers_px) {
  const cv::Rect crop = crop_px & cv::Rect(0, 0, image.cols, image.rows);
  CheckInput(!crop.empty() && scale >= 1, path + ": empty crop for the overlay");
  cv::Mat enlarged, canvas;
  cv::resize(image(crop), enlarged, {}, scale, scale, cv::INTER_NEAREST);
  cv::cvtColor(enlarged, canvas, cv::COLOR_GRAY2BGR);
  // Integer pixel coordinates are pixel centers: pixel c of the crop spans
  // [(c - 0.5) * scale, (c + 0.5) * scale) in the enlargement.
  auto to_canvas = [&](const cv::Point2d& p) {
    return cv::Point2d((p.x - crop.x + 0.5) * scale, (p.y - crop.y + 0.5) * scale);
  };
  const std::vector<cv::Scalar> colors = {{0, 0, 255},   {0, 200, 0},   {255, 0, 0},
                                          {0, 200, 255}, {255, 0, 255}, {255, 255, 0},
                                          {0, 128, 255}, {128, 128, 255}};
  auto mark = [&](const cv::Point2d& p, const cv::Scalar& color, int line) {
    constexpr int kShift = 4;  // sub-pixel drawing: coordinates in 1/16 px
    const cv::Point c(cvRound(p.x * 16), cvRound(p.y * 16));
    const int arm = 10 * 16;
    cv::line(canvas, c - cv::Point(arm, 0), c + cv::Point(arm, 0), color, line, cv::LINE_AA, kShift);
    cv::line(canvas, c - cv::Point(0, arm), c + cv::Point(0, arm), color, line, cv::LINE_AA, kShift);
  };
  auto legend = [&](int row, const std::string& text, const cv::Scalar& color) {
    const cv::Point at(8, 20 + 20 * row);
    cv::rectangle(canvas, at + cv::Point(0, -12), at + cv::Point(14, 2), color, cv::FILLED);
    cv::putText(canvas, text, at + cv::Point(20, 0), cv::FONT_HERSHEY_SIMPLEX, 0.5, color, 1,
                cv::LINE_AA);
  };
  mark(to_canvas(truth_px), {255, 255, 255}, 3);
  legend(0, "ground truth", {255, 255, 255});
  for (std::size_t i = 0; i < centers_px.size(); ++i) {
    const cv::Scalar& color = colors[i % colors.size()];
    mark(to_canvas(centers_px[i].second), color, 1);
    legend(static_cast<int>(i) + 1, centers_px[i].first, color);
  }
  CheckInput(cv::imwrite(path, canvas), path + ": cannot write the overlay");
}

}  // namespace drogue
