# imubench::sensor: the MEMS error model, a pure function of (truth stream, params, seed).
# Links imubench::core and Eigen only (no MuJoCo).
add_library(imubench_sensor
  ${CMAKE_CURRENT_SOURCE_DIR}/src/rng.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sensor_error_terms.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sensor_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sensor_stream.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sensor_timing.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/stream_shape.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/temperature.cpp)
add_library(imubench::sensor ALIAS imubench_sensor)
target_include_directories(imubench_sensor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imubench_sensor PUBLIC imubench::core)
