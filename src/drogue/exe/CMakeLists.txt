add_executable(drogue
  main.cc
  render_command.cc
  eval_command.cc
  locate_command.cc
  locate_flags.cc
  flag_checks.cc
  match_command.cc
  track_command.cc
  calib_command.cc
  train_detector_command.cc
  experiment_command.cc
  diagnose_command.cc
)
target_link_libraries(drogue PRIVATE
  drogue_util drogue_camera drogue_sim drogue_dataset drogue_eval drogue_match drogue_pipeline
  drogue_detect drogue_track drogue_training
  CLI11::CLI11 nlohmann_json::nlohmann_json glog::glog)
drogue_set_warnings(drogue)
drogue_record_includes(drogue OWN exe)
