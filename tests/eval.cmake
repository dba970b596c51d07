# eval/: scoring (imubench::metrics) and PNG figures (imubench::report).
imubench_add_test(attitude_metrics_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/attitude_metrics_test.cpp
  LIBS imubench::metrics)
imubench_add_test(stop_deviation_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/stop_deviation_test.cpp
  LIBS imubench::metrics)
imubench_add_test(plot_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/plot_test.cpp
  LIBS imubench::report imubench_ext_opencv_core imubench_ext_opencv_imgcodecs)
imubench_add_test(png_encoder_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/png_encoder_test.cpp
  LIBS imubench::report imubench_ext_opencv_core imubench_ext_opencv_imgproc imubench_ext_opencv_imgcodecs)
target_include_directories(png_encoder_test PRIVATE ${PROJECT_SOURCE_DIR}/eval/src)
imubench_add_test(score_metrics_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/score_metrics_test.cpp
  LIBS imubench::metrics)
imubench_add_test(phase_split_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/phase_split_test.cpp
  LIBS imubench::metrics)
imubench_add_test(series_reducer_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/series_reducer_test.cpp
  LIBS imubench::report)
