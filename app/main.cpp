// imubench: the testbench's one executable (see app/include/imubench/app/cli.hpp).
#include <iostream>
#include <string>
#include <vector>

#include "imubench/app/cli.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return imubench::app::runCli(args, std::cout, std::cerr);
}
