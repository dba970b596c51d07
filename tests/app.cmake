# app: YAML configuration layer, CLI, run folder, file writers; regression runs of short scenarios.
imubench_add_test(app_config_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/yaml_params_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/writers_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/scenarios_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/numeric_csv_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/preflight_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/yaml_messages_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_outcomes_test.cpp
  LIBS imubench_app)
imubench_add_test(app_regression_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/regression/run_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/regression/estimate_stream_test.cpp
  LIBS imubench_app)
imubench_add_test(app_streamed_run_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/regression/streamed_run_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/unit/run_columns_test.cpp
  LIBS imubench_app)
imubench_add_test(app_free_acceleration_run_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/regression/free_acceleration_run_test.cpp
  LIBS imubench_app)
imubench_add_test(app_progress_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/progress_test.cpp
  LIBS imubench_app)
imubench_add_test(app_log_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/log_reader_test.cpp
  LIBS imubench_app)
imubench_add_test(app_replay_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/replay_test.cpp
  LIBS imubench_app)
imubench_add_test(app_environment_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/environment_defaults_test.cpp
  LIBS imubench_app)

# instructions per sample of a scenario's estimators under callgrind (tools/callgrind_cost.sh)
if(IMUBENCH_BUILD_BENCHMARKS)
  add_executable(estimator_cost ${CMAKE_CURRENT_SOURCE_DIR}/bench/estimator_cost.cpp)
  target_link_libraries(estimator_cost PRIVATE imubench_app)
  # the cost of one Monte Carlo draw on a fixed handling (scenarios/mc_paper_desk_rotation.yaml)
  find_package(benchmark REQUIRED)
  add_executable(draw_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/draw_bench.cpp)
  target_link_libraries(draw_bench PRIVATE imubench_app benchmark::benchmark_main)
  target_compile_definitions(draw_bench PRIVATE IMUBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
imubench_add_test(app_recorded_scenario_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/recorded_scenario_test.cpp
  LIBS imubench_app)
imubench_add_test(app_identify_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/identify_command_test.cpp
  LIBS imubench_app)
imubench_add_test(app_twin_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/twin_command_test.cpp
  LIBS imubench_app)
