# imubench_app: the YAML configuration layer, run pipeline and file writers (everything but main),
# a static library so the tests can drive it. yaml-cpp is used here and nowhere else.
# imubench: the one executable, linking every library of the project.

# the version string of metrics.json: project version plus the git hash at configure time
set(IMUBENCH_GIT_HASH "")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE IMUBENCH_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
endif()
if(IMUBENCH_GIT_HASH)
  set(IMUBENCH_VERSION_STRING "${PROJECT_VERSION} (git ${IMUBENCH_GIT_HASH})")
else()
  set(IMUBENCH_VERSION_STRING "${PROJECT_VERSION}")
endif()

find_package(ZLIB REQUIRED)  # .csv.gz logs

add_library(imubench_app STATIC
  src/errors.cpp
  src/format.cpp
  src/yaml_reader.cpp
  src/yaml_writer.cpp
  src/params_doc.cpp
  src/csv.cpp
  src/estimate_csv.cpp
  src/estimator_stepper.cpp
  src/calibration_tracker.cpp
  src/numeric_csv.cpp
  src/json.cpp
  src/run_folder.cpp
  src/estimator_list.cpp
  src/scenario.cpp
  src/preflight.cpp
  src/summary.cpp
  src/run.cpp
  src/run_columns.cpp
  src/run_metrics.cpp
  src/tree_path.cpp
  src/scenario_template.cpp
  src/batch_spec.cpp
  src/distribution.cpp
  src/montecarlo_spec.cpp
  src/sweep_spec.cpp
  src/batch_runner.cpp
  src/batch_store.cpp
  src/batch_table.cpp
  src/montecarlo_results.cpp
  src/sweep_results.cpp
  src/batch_command.cpp
  src/figure_jobs.cpp
  src/run_figures.cpp
  src/calibration_figures.cpp
  src/parallel.cpp
  src/progress.cpp
  src/line_reader.cpp
  src/log_layout.cpp
  src/log_checks.cpp
  src/log_reader.cpp
  src/log_layout_yaml.cpp
  src/replay_config.cpp
  src/replay.cpp
  src/replay_report.cpp
  src/replay_figures.cpp
  src/benchmark.cpp
  src/replay_command.cpp
  src/recorded_motion.cpp
  src/allan_command.cpp
  src/device_profile_yaml.cpp
  src/identify_command.cpp
  src/twin_run.cpp
  src/twin_report.cpp
  src/twin_command.cpp
  src/cli.cpp)
target_include_directories(imubench_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imubench_app PUBLIC
  imubench_core imubench::truth imubench::sensor imubench::estimator imubench::magfit imubench::metrics
  imubench::report imubench::twin
  yaml-cpp
  PRIVATE ZLIB::ZLIB)
target_compile_definitions(imubench_app PRIVATE
  IMUBENCH_VERSION_STRING="${IMUBENCH_VERSION_STRING}")

add_executable(imubench main.cpp)
target_link_libraries(imubench PRIVATE imubench_app)
