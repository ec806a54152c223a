drogue_add_module(sim SRCS drogue_model.cc probe.cc sensor.cc renderer.cc scenario.cc
  scenario_library.cc scenario_file.cc stage_truth.cc
  DEPS drogue_dataset drogue_camera drogue_util ${OpenCV_LIBS})
target_compile_definitions(drogue_sim PRIVATE
  DROGUE_OPENCV_SAMPLES_DIR="${DROGUE_OPENCV_SAMPLES_DIR}")
drogue_add_test(sim drogue_model SRCS drogue_model_test.cc DEPS drogue_sim)
drogue_add_test(sim probe SRCS probe_test.cc DEPS drogue_sim)
drogue_add_test(sim sensor SRCS sensor_test.cc DEPS drogue_sim)
drogue_add_test(sim renderer SRCS renderer_test.cc DEPS drogue_sim)
drogue_add_test(sim scenario SRCS scenario_test.cc DEPS drogue_sim drogue_dataset)
drogue_add_test(sim scenario_file SRCS scenario_file_test.cc DEPS drogue_sim)
drogue_add_test(sim stage_truth SRCS stage_truth_test.cc DEPS drogue_sim)
