# The include check's table for the fixture tree: low <- high <- top, and a test of low that
# links high. Only low/low.cc breaks the layers.
set(dir "${CMAKE_CURRENT_LIST_DIR}/src/drogue")
drogue_layer(drogue_low DIR "${dir}/low" OWN low)
drogue_layer(drogue_high DIR "${dir}/high" OWN high DEPS drogue_low)
drogue_layer(drogue_top DIR "${dir}/top" OWN top DEPS drogue_high)
drogue_layer(test_low DIR "${dir}/low" SOURCES "${dir}/low/low_test.cc" DEPS drogue_low drogue_high)
