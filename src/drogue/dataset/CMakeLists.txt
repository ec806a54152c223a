drogue_add_module(dataset SRCS groundtruth.cc dataset.cc results.cc recording.cc
  DEPS drogue_camera drogue_util ${OpenCV_LIBS} nlohmann_json::nlohmann_json Threads::Threads)
drogue_add_test(dataset groundtruth SRCS groundtruth_test.cc DEPS drogue_dataset)
drogue_add_test(dataset results SRCS results_test.cc DEPS drogue_dataset)
drogue_add_test(dataset dataset SRCS dataset_test.cc DEPS drogue_dataset)
