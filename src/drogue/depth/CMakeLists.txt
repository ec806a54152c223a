drogue_add_module(depth SRCS roi_pair.cc segmentation.cc depth_map.cc
  DEPS drogue_camera drogue_util ${OpenCV_LIBS})
drogue_add_test(depth roi_pair SRCS roi_pair_test.cc DEPS drogue_depth)
drogue_add_test(depth depth_map SRCS depth_map_test.cc DEPS drogue_depth)
drogue_add_test(depth segmentation SRCS segmentation_test.cc DEPS drogue_depth)
