# imubench::twin: what a recorded log says about its device and its recording (the sensor's noise
# and calibration, the reference's time offset, lever arm and rotation, a disturbing dipole), and
# how far a simulated twin's truth is from the recording. Eigen, the motion spline of sim/ and the
# Allan code of eval/; no MuJoCo, no files.
add_library(imubench_twin
  src/rest_segments.cpp
  src/noise_profile.cpp
  src/reference_alignment.cpp
  src/mag_reference_fit.cpp
  src/mag_latency.cpp
  src/hard_iron_window.cpp
  src/dipole_fit.cpp
  src/reference_noise.cpp
  src/still_at_rest.cpp
  src/truth_residuals.cpp
  src/device_profile.cpp)
add_library(imubench::twin ALIAS imubench_twin)
target_include_directories(imubench_twin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imubench_twin PUBLIC imubench_core imubench::truth imubench::sensor imubench::metrics)
