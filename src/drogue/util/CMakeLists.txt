drogue_add_module(util SRCS progress.cc statistics.cc image.cc parse_number.cc DEPS opencv_core opencv_imgproc)
drogue_add_test(util statistics SRCS statistics_test.cc DEPS drogue_util)
drogue_add_test(util image SRCS image_test.cc DEPS drogue_util)
drogue_add_test(util parse_number SRCS parse_number_test.cc DEPS drogue_util)
