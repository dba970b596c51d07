# imubench::metrics: scoring against truth (evaluation.md). Eigen and the stream types only:
# no sim, no estimator library, no OpenCV.
add_library(imubench_metrics
  src/attitude_error.cpp
  src/stop_deviation.cpp
  src/statistics.cpp
  src/confidence.cpp
  src/gate.cpp
  src/score.cpp
  src/phase_split.cpp
  src/allan.cpp
  src/calibration_metrics.cpp
  src/calibration_window.cpp
  src/disturbance_metrics.cpp)
add_library(imubench::metrics ALIAS imubench_metrics)
target_include_directories(imubench_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imubench_metrics PUBLIC imubench_core)

# imubench::report: PNG figures. The only user of OpenCV (drawing; the PNG files are written with
# zlib), kept out of its public headers.
find_package(ZLIB REQUIRED)
add_library(imubench_report
  src/plot.cpp
  src/series_reducer.cpp
  src/png_file.cpp
  src/png_encoder.cpp
  src/figures.cpp
  src/allan_figure.cpp
  src/heatmap.cpp)
add_library(imubench::report ALIAS imubench_report)
target_link_libraries(imubench_report
  PUBLIC imubench_metrics
  PRIVATE imubench_ext_opencv_core imubench_ext_opencv_imgproc ZLIB::ZLIB)
