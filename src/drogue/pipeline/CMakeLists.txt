drogue_add_module(pipeline SRCS locator.cc box_source.cc debug_images.cc sequence.cc stage_one.cc
  temporal_filter.cc overlay.cc realtime.cc
  DEPS drogue_center drogue_depth drogue_match drogue_detect drogue_track drogue_dataset drogue_camera
       drogue_util ${OpenCV_LIBS} Threads::Threads)
drogue_add_test(pipeline temporal_filter SRCS temporal_filter_test.cc DEPS drogue_pipeline)
drogue_add_test(pipeline stage_one SRCS stage_one_test.cc DEPS drogue_pipeline drogue_training drogue_sim)
drogue_add_test(pipeline locator SRCS locator_test.cc DEPS drogue_pipeline drogue_sim)
drogue_add_test(pipeline sequence SRCS sequence_test.cc DEPS drogue_pipeline drogue_sim)
drogue_add_test(pipeline realtime SRCS realtime_test.cc DEPS drogue_pipeline)
