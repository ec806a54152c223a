drogue_add_module(util SRCS progress.cc statistics.cc image.cc file.cc image_io.cc parse_number.cc
  DEPS opencv_core opencv_imgproc opencv_imgcodecs)
drogue_add_test(util statistics SRCS statistics_test.cc DEPS drogue_util)
drogue_add_test(util image SRCS image_test.cc DEPS drogue_util)
drogue_add_test(util file SRCS file_test.cc DEPS drogue_util)
drogue_add_test(util image_io SRCS image_io_test.cc DEPS drogue_util)
drogue_add_test(util parse_number SRCS parse_number_test.cc DEPS drogue_util)
