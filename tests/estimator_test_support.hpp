#pragma once
// Test helper shared by the estimator suites: read one named diagnostic channel.
#include <gtest/gtest.h>

#include <cmath>
#include <string_view>
#include <vector>

#include "imubench/estimator/estimator.hpp"

namespace imubench::testing {

inline double diagnostic(const Estimator& e, std::string_view name) {
  const auto names = e.diagnosticNames();
  std::vector<double> values(names.size());
  e.diagnostics(values);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return values[i];
  }
  ADD_FAILURE() << "no diagnostic " << name;
  return std::nan("");
}

}  // namespace imubench::testing
