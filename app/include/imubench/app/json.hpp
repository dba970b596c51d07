#pragma once
// A tiny JSON writer for metrics.json and timing.json: pretty-printed, keys in insertion order,
// shortest round-trip numbers, NaN and infinities as null (JSON has no such numbers).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace imubench::app {

class JsonWriter {
 public:
  void beginObject();
  void endObject();
  void beginArray();
  void endArray();
  /// The key of the next member of the current object.
  JsonWriter& key(std::string_view name);
  void number(double x);
  void integer(std::int64_t x);
  void string(std::string_view s);
  void boolean(bool b);

  /// The document; valid once every object and array is closed.
  const std::string& text() const { return out_; }

 private:
  void beforeValue();
  void newline();

  std::string out_;
  std::vector<bool> first_;  ///< per open container: no member written yet
  bool after_key_ = false;
};

/// s as a JSON string literal, quotes included.
std::string jsonQuote(std::string_view s);

}  // namespace imubench::app
