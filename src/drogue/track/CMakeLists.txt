drogue_add_module(track SRCS motion_predictor.cc resize.cc tracker.cc DEPS drogue_util ${OpenCV_LIBS})
drogue_add_test(track resize SRCS resize_test.cc DEPS drogue_track)
drogue_add_test(track tracker SRCS tracker_test.cc DEPS drogue_track)
drogue_add_test(track motion_predictor SRCS motion_predictor_test.cc DEPS drogue_track)
