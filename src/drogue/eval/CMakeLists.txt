drogue_add_module(eval SRCS metrics.cc experiment.cc experiment_figures.cc groundtruth_box.cc plot.cc budget.cc robustness.cc
  DEPS drogue_pipeline drogue_sim drogue_dataset drogue_util nlohmann_json::nlohmann_json
       ${OpenCV_LIBS})
drogue_add_test(eval metrics SRCS metrics_test.cc DEPS drogue_eval)
drogue_add_test(eval experiment SRCS experiment_test.cc DEPS drogue_eval)
drogue_add_test(eval groundtruth_box SRCS groundtruth_box_test.cc DEPS drogue_eval)
drogue_add_test(eval budget SRCS budget_test.cc DEPS drogue_eval)
drogue_add_test(eval robustness SRCS robustness_test.cc DEPS drogue_eval)
