# libFuzzer targets of the input readers (IMUBENCH_BUILD_FUZZERS=ON, clang; see fuzz/README.md).
# Each is also a short ctest run under the label `fuzz`, from its seed corpus, with ASan and UBSan.

set(IMUBENCH_FUZZ_SECONDS 60 CACHE STRING "Length of each fuzz target's ctest run (s)")

# imubench_add_fuzzer(name SOURCE file SEEDS dir... [DICT file])
function(imubench_add_fuzzer name)
  cmake_parse_arguments(F "" "SOURCE;DICT" "SEEDS" ${ARGN})
  add_executable(${name} ${F_SOURCE})
  target_link_libraries(${name} PRIVATE imubench_app)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name})
  file(MAKE_DIRECTORY ${corpus} ${artifacts})
  set(options -max_total_time=${IMUBENCH_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10 -print_final_stats=1
      -artifact_prefix=${artifacts}/)
  if(F_DICT)
    list(APPEND options -dict=${F_DICT})
  endif()
  # new inputs go into the build tree's corpus; the seed folders are only read
  add_test(NAME ${name} COMMAND ${name} ${options} ${corpus} ${F_SEEDS})
  # leaks are reported by default, UB aborts (-fno-sanitize-recover); .ci/sanitize adds suppressions
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

imubench_add_fuzzer(scenario_fuzz SOURCE scenario_fuzz.cpp
  SEEDS ${PROJECT_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_SOURCE_DIR}/seeds/scenario
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/scenario.dict)
imubench_add_fuzzer(numeric_csv_fuzz SOURCE numeric_csv_fuzz.cpp
  SEEDS ${PROJECT_SOURCE_DIR}/tests/data ${CMAKE_CURRENT_SOURCE_DIR}/seeds/csv)
imubench_add_fuzzer(log_fuzz SOURCE log_fuzz.cpp
  SEEDS ${PROJECT_SOURCE_DIR}/tests/data ${CMAKE_CURRENT_SOURCE_DIR}/seeds/log ${CMAKE_CURRENT_SOURCE_DIR}/seeds/csv)
imubench_add_fuzzer(replay_config_fuzz SOURCE replay_config_fuzz.cpp
  SEEDS ${PROJECT_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_SOURCE_DIR}/seeds/replay
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/replay.dict)
# the spec readers read their base scenario files from scenarios/, held in memory (scenario_files.hpp)
imubench_add_fuzzer(sweep_spec_fuzz SOURCE sweep_spec_fuzz.cpp
  SEEDS ${PROJECT_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_SOURCE_DIR}/seeds/batch
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/batch.dict)
imubench_add_fuzzer(montecarlo_spec_fuzz SOURCE montecarlo_spec_fuzz.cpp
  SEEDS ${PROJECT_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_SOURCE_DIR}/seeds/batch
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/batch.dict)
foreach(spec_fuzzer sweep_spec_fuzz montecarlo_spec_fuzz)
  target_compile_definitions(${spec_fuzzer} PRIVATE IMUBENCH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
endforeach()
