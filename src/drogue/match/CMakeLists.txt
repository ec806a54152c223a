drogue_add_module(match SRCS gms.cc feature_match.cc rectified_filter.cc row_zncc.cc
  DEPS drogue_util ${OpenCV_LIBS})
drogue_add_test(match gms SRCS gms_test.cc DEPS drogue_match)
drogue_add_test(match feature_match SRCS feature_match_test.cc DEPS drogue_match)
drogue_add_test(match rectified_filter SRCS rectified_filter_test.cc DEPS drogue_match)
drogue_add_test(match row_zncc SRCS row_zncc_test.cc DEPS drogue_match)
