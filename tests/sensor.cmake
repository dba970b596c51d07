# Sensor model: portable randomness and the MEMS error model.
imubench_add_test(rng_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/rng_test.cpp
  LIBS imubench::sensor)
imubench_add_test(sensor_model_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/sensor_model_test.cpp
  LIBS imubench::sensor)
imubench_add_test(sensor_error_terms_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/sensor_error_terms_test.cpp LIBS imubench::sensor)
imubench_add_test(sensor_timing_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/sensor_timing_test.cpp
  LIBS imubench::sensor)
# the sensor model in chunks: the bits of measure() on the whole stream
imubench_add_test(sensor_stream_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/sensor_stream_test.cpp
  LIBS imubench::sensor)
imubench_add_test(sensor_temperature_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/sensor_temperature_test.cpp LIBS imubench::sensor)
# the new sensor keys through the scenario reader, the CLI and a run
imubench_add_test(sensor_app_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/sensor_app_test.cpp
  LIBS imubench_app)
