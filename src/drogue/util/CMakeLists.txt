drogue_add_module(util SRCS progress.cc statistics.cc DEPS)
drogue_add_test(util statistics SRCS statistics_test.cc DEPS drogue_util)
