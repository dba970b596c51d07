# Tests of the ellipsoid-fit baseline (estimator/magfit.cmake).
imubench_add_test(ellipsoid_fit_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/ellipsoid_fit_test.cpp LIBS imubench::magfit imubench::estimator)

if(IMUBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(ellipsoid_fit_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/ellipsoid_fit_bench.cpp)
  target_link_libraries(ellipsoid_fit_bench PRIVATE imubench::magfit benchmark::benchmark_main)
endif()
