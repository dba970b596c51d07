# Sensor model: portable randomness and the MEMS error model.
imubench_add_test(rng_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/rng_test.cpp
  LIBS imubench::sensor)
imubench_add_test(sensor_model_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/sensor_model_test.cpp
  LIBS imubench::sensor)
imubench_add_test(sensor_error_terms_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/sensor_error_terms_test.cpp LIBS imubench::sensor)
