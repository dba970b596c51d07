#include "imubench/app/yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <utility>

#include <yaml-cpp/eventhandler.h>

#include "imubench/app/errors.hpp"
#include "imubench/app/format.hpp"

namespace imubench::app {
namespace {

/// "must be >= 0 (deg/s)"
std::string rangeReason(const Field& field) {
  std::string r = field.range.describe() == "any finite number" ? "must be a finite number"
                                                                 : "must be " + field.range.describe();
  if (field.unit != nullptr && std::string(field.unit) != "-" && *field.unit != '\0') {
    r += std::string(" (") + field.unit + ")";
  }
  return r;
}

std::string indexKey(const std::string& key, int i) { return key + "[" + std::to_string(i) + "]"; }

/// Most unknown keys reported one by one in a map; the rest are counted in one line.
constexpr std::size_t kMaxUnknownKeysPerMap = 10;

// the tags of plain and explicitly typed scalars; "!" is a quoted scalar, which YAML reads as a string
constexpr const char* kPlainTag = "?";
bool numberTag(const std::string& tag) {
  return tag == kPlainTag || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

/// YAML 1.2's spellings of infinity and not-a-number, which from_chars does not read.
bool yamlNonFinite(const std::string& s) {
  static const char* const kSpellings[] = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF", "-.inf",
                                           "-.Inf", "-.INF", ".nan", ".NaN", ".NAN"};
  return std::any_of(std::begin(kSpellings), std::end(kSpellings), [&](const char* k) { return s == k; });
}

/// True for a number too large (or too small) for a double, e.g. 1e400, which parseDouble() refuses.
bool parseDoubleOverflows(const std::string& text) {
  double x = 0.0;
  const char* begin = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
  const auto result = std::from_chars(begin, text.data() + text.size(), x);
  return result.ec == std::errc::result_out_of_range && result.ptr == text.data() + text.size();
}

/// "!!str" for yaml-cpp's long form of a standard tag, the tag itself otherwise.
std::string shortTag(const std::string& tag) {
  const std::string standard = "tag:yaml.org,2002:";
  return tag.rfind(standard, 0) == 0 ? "!!" + tag.substr(standard.size()) : tag;
}

/// The closing quote of the quoted scalar that opens at text[open], or npos: a '"' ends it unless
/// escaped by '\\'; a '\'' ends it unless doubled.
std::size_t closingQuote(const std::string& text, std::size_t open) {
  const char quote = text[open];
  for (std::size_t i = open + 1; i < text.size(); ++i) {
    if (quote == '"' && text[i] == '\\') {
      ++i;
    } else if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;
        continue;
      }
      return i;
    }
  }
  return std::string::npos;
}

/// yaml-cpp 0.7 reads a quoted scalar left open to the end of the file as a value holding the rest
/// of the file, so the missing quote would surface as missing keys. Reports the first such scalar.
void findUnterminatedQuote(const YAML::Node& node, const std::string& text, const std::string& file,
                           std::vector<std::string>& errors) {
  if (!errors.empty()) return;
  if (node.IsScalar()) {
    const auto pos = static_cast<std::size_t>(node.Mark().pos);
    if (node.Tag() == "!" && pos < text.size() && (text[pos] == '"' || text[pos] == '\'') &&
        closingQuote(text, pos) == std::string::npos) {
      errors.push_back(locate(file, node.Mark()) + "a quoted value is not closed: " + printable(text.substr(pos)));
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) findUnterminatedQuote(item, text, file, errors);
  } else if (node.IsMap()) {
    for (const auto& entry : node) {
      findUnterminatedQuote(entry.first, text, file, errors);
      findUnterminatedQuote(entry.second, text, file, errors);
    }
  }
}

/// Follows the documents of a text through yaml-cpp's event parser, for their start marks only.
/// yaml-cpp 0.7 (Debian 12) can start a document on a token that its document parser neither takes
/// nor refuses: a ',' outside [ ] and { } where a document's value would begin ("[1],", "{a: 1}, {b: 2}",
/// "--- ,", "'x',y", a lone ","). It leaves the token unread, starts the next document on it again,
/// and LoadAll() loops forever, adding an empty document each time (jbeder/yaml-cpp#1040; 0.8 stops
/// with the same check: a document that reads nothing ends the stream).
class DocumentStarts final : public YAML::EventHandler {
 public:
  /// Where the current document starts, and whether it starts where the previous one did.
  YAML::Mark start;
  bool stuck = false;

  void OnDocumentStart(const YAML::Mark& mark) override {
    stuck = documents_ > 0 && mark.pos == start.pos;
    start = mark;
    ++documents_;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

 private:
  std::size_t documents_ = 0;
};

/// InputError at the first token that yaml-cpp's parser would stop on without reading it (see
/// DocumentStarts); lets a YAML::Exception of a malformed text through.
void refuseUnreadToken(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts starts;
  while (parser.HandleNextDocument(starts)) {
    if (!starts.stuck) continue;
    const auto pos = static_cast<std::size_t>(starts.start.pos);
    if (pos < text.size() && text[pos] == ',') {
      throw InputError(locate(file, starts.start) +
                       "malformed YAML: a ',' outside [ ] and { } (a comma separates the items of a [ ] list or "
                       "a { } map, and nothing else)");
    }
    throw InputError(locate(file, starts.start) + "malformed YAML: cannot read on from here: " +
                     printable(text.substr(std::min(pos, text.size()))));
  }
}

}  // namespace

YAML::Node loadYaml(const std::string& text, const std::string& file) {
  std::vector<YAML::Node> documents;
  try {
    refuseUnreadToken(text, file);  // before LoadAll(), which would never return
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw InputError(locate(file, e.mark) + "malformed YAML: " + printable(e.msg));
  }
  if (documents.size() > 1) {
    // a second document (after ---) would otherwise be dropped without a word
    throw InputError(locate(file, documents[1].Mark()) +
                     "a second YAML document: a config file holds one (remove the --- line or split the file)");
  }
  const YAML::Node root = documents.empty() ? YAML::Node() : documents.front();
  std::vector<std::string> quote_errors;
  findUnterminatedQuote(root, text, file, quote_errors);
  if (!quote_errors.empty()) throw InputError(quote_errors);
  return root;
}

std::string readConfigText(const std::filesystem::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) {
    throw InputError(path.string() + ": cannot read the " + what + " file (does it exist?)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string locate(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null()) return file + ": ";
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) + ": ";
}

std::string joinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::string showNode(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(empty)";
  if (node.IsScalar()) return printable(node.Scalar());
  YAML::Emitter emitter;
  emitter << YAML::Flow << node;
  return printable(emitter.c_str());
}

YamlReader::YamlReader(const YAML::Node& map, std::string path, std::string file,
                       std::vector<std::string>& errors)
    : mark_(map.IsDefined() ? map.Mark() : YAML::Mark::null_mark()),
      path_(std::move(path)),
      file_(std::move(file)),
      errors_(errors) {
  if (!map.IsDefined() || !map.IsMap()) return;
  for (auto it = map.begin(); it != map.end(); ++it) {
    Entry entry{it->first.IsScalar() ? it->first.Scalar() : showNode(it->first), it->first, it->second, false};
    // YAML forbids a key twice in one map; yaml-cpp keeps both, and a reader would see the first
    const auto first = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.key == entry.key; });
    if (first != entries_.end()) {
      errors_.push_back(locate(file_, entry.key_node.Mark()) + joinKey(path_, printable(entry.key)) +
                        ": duplicate key (first given at line " + std::to_string(first->key_node.Mark().line + 1) + ")");
      continue;
    }
    entries_.push_back(std::move(entry));
  }
}

const YAML::Node* YamlReader::take(const std::string& key) {
  asked_.push_back(key);
  for (auto& entry : entries_) {
    if (entry.key == key) {
      entry.known = true;
      return &entry.value;
    }
  }
  return nullptr;
}

std::string YamlReader::where() const { return locate(file_, mark_); }

void YamlReader::error(const YAML::Node& node, const std::string& key, const std::string& reason) {
  const YAML::Mark mark = node.IsDefined() && !node.Mark().is_null() ? node.Mark() : mark_;
  errors_.push_back(locate(file_, mark) + joinKey(path_, key) + " = " + showNode(node) + ": " + reason);
}

bool YamlReader::scalarText(const YAML::Node& node, const std::string& key, std::string& text) {
  if (!node.IsScalar()) {
    error(node, key, "expected a single value");
    return false;
  }
  text = node.Scalar();
  return true;
}

bool YamlReader::number(const YAML::Node& node, const std::string& key, const Field& field,
                        double& yaml_value) {
  if (!node.IsScalar()) {
    error(node, key, "expected a number");
    return false;
  }
  // a quoted scalar ("5") or one tagged !!str is a string in YAML, not a number
  if (!numberTag(node.Tag())) {
    error(node, key, node.Tag() == "!" ? "expected a number, got a quoted string"
                                       : "expected a number, got a value tagged " + shortTag(node.Tag()));
    return false;
  }
  const std::string& text = node.Scalar();
  if (yamlNonFinite(text)) {
    error(node, key, "not a finite number; " + rangeReason(field));
    return false;
  }
  if (!parseDouble(text, yaml_value)) {
    error(node, key, parseDoubleOverflows(text) ? "beyond the range of a double; " + rangeReason(field)
                                                : "expected a number, got a string");
    return false;
  }
  if (!std::isfinite(yaml_value) || !field.range.contains(yaml_value)) {
    error(node, key, rangeReason(field));
    return false;
  }
  return true;
}

void YamlReader::value(const Field& field, double& member) {
  const YAML::Node* node = take(field.key);
  double y = 0.0;
  if (node != nullptr && number(*node, field.key, field, y)) member = fromYaml(field, y);
}

void YamlReader::value(const Field& field, int& member) {
  const YAML::Node* node = take(field.key);
  double y = 0.0;
  if (node == nullptr || !number(*node, field.key, field, y)) return;
  int i = 0;
  const std::string& s = node->Scalar();
  const auto result = std::from_chars(s.data(), s.data() + s.size(), i);
  if (result.ec == std::errc::result_out_of_range) {
    error(*node, field.key, "beyond the range of an integer here (at most " +
                                std::to_string(std::numeric_limits<int>::max()) + ")");
    return;
  }
  if (result.ec != std::errc() || result.ptr != s.data() + s.size()) {
    error(*node, field.key, "expected an integer");
    return;
  }
  member = i;
}

void YamlReader::value(const Field& field, std::uint64_t& member) {
  const YAML::Node* node = take(field.key);
  double y = 0.0;
  if (node == nullptr || !number(*node, field.key, field, y)) return;
  std::uint64_t u = 0;
  const std::string& s = node->Scalar();
  const auto result = std::from_chars(s.data(), s.data() + s.size(), u);
  if (result.ec != std::errc() || result.ptr != s.data() + s.size()) {
    error(*node, field.key, "expected a non-negative integer");
    return;
  }
  member = u;
}

void YamlReader::value(const Field& field, bool& member) {
  const YAML::Node* node = take(field.key);
  std::string s;
  if (node == nullptr || !scalarText(*node, field.key, s)) return;
  const bool is_true = s == "true" || s == "True" || s == "TRUE";
  const bool is_false = s == "false" || s == "False" || s == "FALSE";
  if (!(node->Tag() == kPlainTag || node->Tag() == "tag:yaml.org,2002:bool") || !(is_true || is_false)) {
    error(*node, field.key, "expected true or false");
    return;
  }
  member = is_true;
}

void YamlReader::value(const Field& field, std::string& member) {
  const YAML::Node* node = take(field.key);
  std::string s;
  if (node != nullptr && scalarText(*node, field.key, s)) member = s;
}

void YamlReader::value(const Field& field, Eigen::Vector3d& member) {
  const YAML::Node* node = take(field.key);
  if (node == nullptr) return;
  if (!node->IsSequence() || node->size() != 3) {
    error(*node, field.key, "expected a sequence of 3 numbers, e.g. [0, 0, 0]");
    return;
  }
  Eigen::Vector3d v = member;
  bool ok = true;
  for (int i = 0; i < 3; ++i) {
    double y = 0.0;
    if (number((*node)[static_cast<std::size_t>(i)], indexKey(field.key, i), field, y)) {
      v[i] = fromYaml(field, y);
    } else {
      ok = false;
    }
  }
  if (ok) member = v;
}

void YamlReader::value(const Field& field, Eigen::Matrix3d& member) {
  const YAML::Node* node = take(field.key);
  if (node == nullptr) return;
  const char* kShape = "expected a 3x3 matrix as 3 rows of 3 numbers, e.g. [[1, 0, 0], [0, 1, 0], [0, 0, 1]]";
  if (!node->IsSequence() || node->size() != 3) {
    error(*node, field.key, kShape);
    return;
  }
  Eigen::Matrix3d m = member;
  bool ok = true;
  for (int r = 0; r < 3; ++r) {
    const YAML::Node row = (*node)[static_cast<std::size_t>(r)];
    const std::string row_key = indexKey(field.key, r);
    if (!row.IsSequence() || row.size() != 3) {
      error(row, row_key, kShape);
      ok = false;
      continue;
    }
    for (int c = 0; c < 3; ++c) {
      double y = 0.0;
      if (number(row[static_cast<std::size_t>(c)], indexKey(row_key, c), field, y)) {
        m(r, c) = fromYaml(field, y);
      } else {
        ok = false;
      }
    }
  }
  if (ok) member = m;
}

void YamlReader::reportUnknownKeys() {
  std::vector<std::string> valid = asked_;
  std::sort(valid.begin(), valid.end());
  valid.erase(std::unique(valid.begin(), valid.end()), valid.end());
  std::string list;
  for (const auto& k : valid) list += (list.empty() ? "" : ", ") + k;
  std::size_t unknown = 0;
  for (const auto& entry : entries_) {
    if (entry.known || ++unknown > kMaxUnknownKeysPerMap) continue;
    errors_.push_back(locate(file_, entry.key_node.Mark()) + joinKey(path_, printable(entry.key)) +
                      ": unknown key" + (list.empty() ? " (this map takes no keys)" : " (valid keys: " + list + ")"));
  }
  if (unknown > kMaxUnknownKeysPerMap) {
    errors_.push_back(where() + (path_.empty() ? "the top level" : path_) + ": " +
                      std::to_string(unknown - kMaxUnknownKeysPerMap) + " more unknown keys not listed");
  }
}

}  // namespace imubench::app
