drogue_add_module(camera SRCS stereo_rig.cc calibration_io.cc rectification.cc
  calibration_import.cc plain_yaml.cc chessboard_calibration.cc
  DEPS drogue_util ${OpenCV_LIBS})
drogue_add_test(camera stereo_rig SRCS stereo_rig_test.cc DEPS drogue_camera)
drogue_add_test(camera calibration_io SRCS calibration_io_test.cc DEPS drogue_camera)
drogue_add_test(camera rectification SRCS rectification_test.cc DEPS drogue_camera)
drogue_add_test(camera calibration_import SRCS calibration_import_test.cc DEPS drogue_camera)
if(TARGET test_camera_calibration_import)
  target_compile_definitions(test_camera_calibration_import PRIVATE
    DROGUE_CAMERA_TESTDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/testdata")
endif()
drogue_add_test(camera chessboard_calibration SRCS chessboard_calibration_test.cc
  DEPS drogue_camera)
drogue_add_test(camera plain_yaml SRCS plain_yaml_test.cc DEPS drogue_camera)
