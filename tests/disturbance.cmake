# Magnetic disturbances: the field model and labels (sim), their scoring (eval), the end-to-end run
# and bad scenario input.
imubench_add_test(mag_disturbance_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/mag_disturbance_test.cpp
  LIBS imubench::truth)
imubench_add_test(disturbance_metrics_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/disturbance_metrics_test.cpp
  LIBS imubench::metrics)
imubench_add_test(disturbance_app_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/regression/disturbance_run_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/disturbance_bad_input_test.cpp
  LIBS imubench_app)
