# Google Benchmark programs (built with the project, not tests): see bench/README.md.
add_executable(drogue_bench drogue_bench.cc)
target_link_libraries(drogue_bench PRIVATE
  drogue_eval drogue_pipeline drogue_detect drogue_track drogue_sim drogue_camera ${OpenCV_LIBS}
  benchmark::benchmark)
drogue_set_warnings(drogue_bench)
drogue_record_includes(drogue_bench)
