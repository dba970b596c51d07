# imubench::truth: MuJoCo simulation of the scripted handling -> TruthStream. MuJoCo stays here.
# imubench::sensor: the MEMS error model, a pure function of (truth, params, seed). No MuJoCo.
include(${CMAKE_CURRENT_SOURCE_DIR}/truth.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sensor.cmake)
