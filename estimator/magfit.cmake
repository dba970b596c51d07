# imubench::magfit: batch ellipsoid-fit calibration of the magnetometer (algebraic seed + Ceres).
# The only Ceres user; imubench_estimator stays Eigen-only. Debian's Ceres pulls glog/gflags in:
# the library never calls InitGoogleLogging, so glog writes (to stderr only) and no log files.
find_package(Ceres REQUIRED)
add_library(imubench_magfit
  ${CMAKE_CURRENT_SOURCE_DIR}/src/magfit/algebraic_fit.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/magfit/ellipsoid_fit.cpp)
add_library(imubench::magfit ALIAS imubench_magfit)
target_include_directories(imubench_magfit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(imubench_magfit PUBLIC imubench_core PRIVATE Ceres::ceres)
