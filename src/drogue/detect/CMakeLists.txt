drogue_add_module(detect SRCS channel_features.cc boosted_model.cc detector.cc training.cc
  DEPS drogue_sim drogue_camera drogue_util ${OpenCV_LIBS})
target_compile_definitions(drogue_detect PRIVATE DROGUE_DATA_DIR="${DROGUE_DATA_DIR}")
drogue_add_test(detect boosted_model SRCS boosted_model_test.cc DEPS drogue_detect)
drogue_add_test(detect detector SRCS detector_test.cc DEPS drogue_detect)
drogue_add_test(detect training SRCS training_test.cc DEPS drogue_detect)
