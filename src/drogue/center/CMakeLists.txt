drogue_add_module(center SRCS
  double_gaussian.cc
  ring_edges.cc
  paper_eq2.cc
  subpixel_edges.cc
  ellipse.cc
  baselines.cc
  paper_center.cc
  hole_finding.cc
  circle_fit_3d.cc
  stereo_model.cc
  methods.cc
  DEPS drogue_depth drogue_match drogue_camera drogue_util ${OpenCV_LIBS} Ceres::ceres Eigen3::Eigen)

drogue_add_test(center double_gaussian SRCS double_gaussian_test.cc DEPS drogue_center)
drogue_add_test(center ring_edges SRCS ring_edges_test.cc DEPS drogue_center)
drogue_add_test(center paper_eq2 SRCS paper_eq2_test.cc DEPS drogue_center)
drogue_add_test(center subpixel_edges SRCS subpixel_edges_test.cc DEPS drogue_center)
drogue_add_test(center ellipse SRCS ellipse_test.cc DEPS drogue_center)
drogue_add_test(center hole_finding SRCS hole_finding_test.cc DEPS drogue_center)
drogue_add_test(center circle_fit_3d SRCS circle_fit_3d_test.cc DEPS drogue_center)
drogue_add_test(center baselines SRCS baselines_test.cc DEPS drogue_center)
drogue_add_test(center stereo_model SRCS stereo_model_test.cc DEPS drogue_center drogue_sim)
drogue_add_test(center eq2_geometry SRCS eq2_geometry_test.cc DEPS drogue_center)
drogue_add_test(center paper_center SRCS paper_center_test.cc DEPS drogue_center drogue_sim)
