drogue_add_module(training SRCS detector_training.cc
  DEPS drogue_detect drogue_sim drogue_util ${OpenCV_LIBS})
drogue_add_test(training detector_training SRCS detector_training_test.cc DEPS drogue_training)
