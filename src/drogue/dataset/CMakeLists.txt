drogue_add_module(dataset SRCS groundtruth.cc DEPS drogue_camera drogue_util ${OpenCV_LIBS})
