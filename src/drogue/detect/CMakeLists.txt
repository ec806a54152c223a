drogue_add_module(detect SRCS channel_features.cc boosted_model.cc detector.cc resize_area.cc
  DEPS drogue_util ${OpenCV_LIBS})
target_compile_definitions(drogue_detect PRIVATE DROGUE_DATA_DIR="${DROGUE_DATA_DIR}")
# The tests take their inputs from detector training's renders (a test-only dependency).
drogue_add_test(detect boosted_model SRCS boosted_model_test.cc DEPS drogue_detect drogue_training)
drogue_add_test(detect detector SRCS detector_test.cc DEPS drogue_detect drogue_training)
