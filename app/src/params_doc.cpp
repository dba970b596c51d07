#include "imubench/app/params_doc.hpp"

namespace imubench::app {

std::string markdownTable(const std::vector<ParamDoc>& rows) {
  auto cell = [](const std::string& s) {
    std::string c;
    for (const char ch : s) c += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return c;
  };
  std::string s = "| key | unit | default | valid | meaning |\n|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    s += "| `" + row.key + "` | " + cell(row.unit) + " | `" + row.default_value + "` | " + cell(row.range) +
         " | " + cell(row.doc) + " |\n";
  }
  return s;
}

}  // namespace imubench::app
