drogue_add_module(eval SRCS metrics.cc DEPS drogue_dataset drogue_util nlohmann_json::nlohmann_json)
drogue_add_test(eval metrics SRCS metrics_test.cc DEPS drogue_eval)
