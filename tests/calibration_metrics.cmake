# Magnetometer calibration metrics (eval/calibration_metrics.hpp) on hand-worked cases.
imubench_add_test(calibration_metrics_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/calibration_metrics_test.cpp
  LIBS imubench::metrics)
imubench_add_test(calibration_run_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/regression/calibration_run_test.cpp
  LIBS imubench_app)
