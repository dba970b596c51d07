# Imported targets for the Debian packages whose CMake configs are incomplete (design.md):
# MuJoCo 2.2.2's config wants libqhull-dev and OpenGL; OpenCV's per-module packages ship no
# config at all. We only need headers and one shared library each.

function(imubench_import_library target header library)
  find_path(${target}_INCLUDE_DIR ${header} REQUIRED)
  find_library(${target}_LIBRARY ${library} REQUIRED)
  add_library(${target} UNKNOWN IMPORTED)
  set_target_properties(${target} PROPERTIES
    IMPORTED_LOCATION "${${target}_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${${target}_INCLUDE_DIR}")
endfunction()

imubench_import_library(imubench_ext_mujoco mujoco/mujoco.h mujoco)

find_path(IMUBENCH_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs)
  find_library(IMUBENCH_OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  add_library(imubench_ext_opencv_${module} UNKNOWN IMPORTED)
  set_target_properties(imubench_ext_opencv_${module} PROPERTIES
    IMPORTED_LOCATION "${IMUBENCH_OPENCV_${module}_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${IMUBENCH_OPENCV_INCLUDE_DIR}")
endforeach()

find_package(yaml-cpp REQUIRED)  # target yaml-cpp (no namespace in 0.7)
