# Allan deviation (eval/allan.hpp) and the `imubench allan` subcommand.
imubench_add_test(allan_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/unit/allan_test.cpp
  LIBS imubench::metrics imubench::sensor)
imubench_add_test(allan_command_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/allan_command_test.cpp
  LIBS imubench_app)
