# sim area: MuJoCo conventions, the motion script, and the truth stream's physical consistency.
imubench_add_test(mujoco_conventions_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/conventions/mujoco_conventions_test.cpp
  LIBS imubench::core imubench_ext_mujoco)
imubench_add_test(motion_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/motion_test.cpp
  LIBS imubench::truth)
imubench_add_test(recorded_motion_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/recorded_motion_test.cpp
  LIBS imubench::truth)
imubench_add_test(truth_consistency_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/truth_consistency_test.cpp
  LIBS imubench::truth)
# the truth stream in chunks: the bits of the whole one (shapeOf() lives in imubench::sensor)
imubench_add_test(simulation_chunks_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/simulation_chunks_test.cpp
  LIBS imubench::truth imubench::sensor)

if(IMUBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(simulate_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/simulate_bench.cpp)
  target_link_libraries(simulate_bench PRIVATE imubench::truth benchmark::benchmark_main)
endif()
