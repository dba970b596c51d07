#include "imubench/app/errors.hpp"

#include <utility>

namespace imubench::app {
namespace {

std::string joinLines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& line : lines) {
    if (!s.empty()) s += '\n';
    s += line;
  }
  return s;
}

}  // namespace

InputError::InputError(std::vector<std::string> messages)
    : std::runtime_error(joinLines(messages)), messages_(std::move(messages)) {}

}  // namespace imubench::app
