#pragma once
// The ReadFile of the spec fuzzers: the project's scenarios/*.yaml, read once into memory, served
// by file name whatever the directory a spec gives. So a spec's `scenario: x.yaml` resolves as
// the seeds from scenarios/ expect, without the fuzzer reading files per input.

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "imubench/app/batch_spec.hpp"

namespace imubench::fuzz {

inline const std::map<std::string, std::string>& scenarioFiles() {
  static const std::map<std::string, std::string> files = [] {
    std::map<std::string, std::string> read;
    for (const auto& entry : std::filesystem::directory_iterator(IMUBENCH_SCENARIO_DIR)) {
      if (entry.path().extension() != ".yaml") continue;
      std::ifstream in(entry.path(), std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      read.emplace(entry.path().filename().string(), text.str());
    }
    return read;
  }();
  return files;
}

inline const app::ReadFile kReadScenarioFile = [](const std::filesystem::path& path) -> std::optional<std::string> {
  const auto& files = scenarioFiles();
  const auto it = files.find(path.filename().string());
  if (it == files.end()) return std::nullopt;
  return it->second;
};

}  // namespace imubench::fuzz
