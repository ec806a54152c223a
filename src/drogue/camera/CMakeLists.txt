drogue_add_module(camera SRCS stereo_rig.cc calibration_io.cc rectification.cc
  DEPS drogue_util ${OpenCV_LIBS})
drogue_add_test(camera stereo_rig SRCS stereo_rig_test.cc DEPS drogue_camera)
drogue_add_test(camera rectification SRCS rectification_test.cc DEPS drogue_camera)
