# imubench::core: the stream types and parameter reflection (header-only, Eigen only).
add_library(imubench_core INTERFACE)
target_include_directories(imubench_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imubench_core INTERFACE Eigen3::Eigen)
add_library(imubench::core ALIAS imubench_core)

# imubench::estimator: every attitude estimator. Links Eigen only (checked by tests/estimator_purity).
add_library(imubench_estimator)
add_library(imubench::estimator ALIAS imubench_estimator)
target_include_directories(imubench_estimator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imubench_estimator PUBLIC imubench_core)
include(${CMAKE_CURRENT_SOURCE_DIR}/calibration.cmake)  # bias tracker, magnetometer EKF, gate
include(${CMAKE_CURRENT_SOURCE_DIR}/filters.cmake)      # complementary, Mahony, Madgwick, paper, registry
include(${CMAKE_CURRENT_SOURCE_DIR}/magfit.cmake)       # ellipsoid-fit baseline (Ceres)
