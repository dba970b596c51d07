# Each area registers its own gtest executables with imubench_add_test().
function(imubench_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    IMUBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sensor.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/calibration.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/filters.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/eval.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/app.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/allan.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/magfit.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/calibration_metrics.cmake)
