drogue_add_module(util SRCS progress.cc DEPS)
