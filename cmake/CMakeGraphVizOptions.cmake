# Options of `cmake --graphviz`: one graph of the modules and the executables, without the
# tests and the third-party libraries.
set(GRAPHVIZ_GRAPH_NAME "drogue")
set(GRAPHVIZ_IGNORE_TARGETS "^test_" "^opencv_" "::")
set(GRAPHVIZ_EXTERNAL_LIBS FALSE)
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
