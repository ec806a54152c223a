drogue_add_module(pipeline SRCS locator.cc debug_images.cc groundtruth_box.cc sequence.cc
  DEPS drogue_center drogue_depth drogue_match drogue_track drogue_dataset drogue_camera
       drogue_util ${OpenCV_LIBS})
