#include "imubench/app/json.hpp"

#include <cmath>
#include <cstdio>

#include "imubench/app/format.hpp"

namespace imubench::app {

std::string jsonQuote(std::string_view s) {
  std::string q = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': q += "\\\""; break;
      case '\\': q += "\\\\"; break;
      case '\n': q += "\\n"; break;
      case '\t': q += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          q += buf;
        } else {
          q += c;
        }
    }
  }
  return q + "\"";
}

void JsonWriter::newline() {
  out_ += '\n';
  out_.append(2 * first_.size(), ' ');
}

void JsonWriter::beforeValue() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  // a bare value inside an array
  if (!first_.empty()) {
    if (!first_.back()) out_ += ',';
    first_.back() = false;
    newline();
  }
}

JsonWriter& JsonWriter::key(std::string_view name) {
  if (!first_.back()) out_ += ',';
  first_.back() = false;
  newline();
  out_ += jsonQuote(name) + ": ";
  after_key_ = true;
  return *this;
}

void JsonWriter::beginObject() {
  beforeValue();
  out_ += '{';
  first_.push_back(true);
}

void JsonWriter::endObject() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) newline();
  out_ += '}';
  if (first_.empty()) out_ += '\n';
}

void JsonWriter::beginArray() {
  beforeValue();
  out_ += '[';
  first_.push_back(true);
}

void JsonWriter::endArray() {
  const bool empty = first_.back();
  first_.pop_back();
  if (!empty) newline();
  out_ += ']';
}

void JsonWriter::number(double x) {
  beforeValue();
  if (std::isfinite(x)) {
    appendDouble(out_, x);
  } else {
    out_ += "null";
  }
}

void JsonWriter::integer(std::int64_t x) {
  beforeValue();
  out_ += std::to_string(x);
}

void JsonWriter::string(std::string_view s) {
  beforeValue();
  out_ += jsonQuote(s);
}

void JsonWriter::boolean(bool b) {
  beforeValue();
  out_ += b ? "true" : "false";
}

}  // namespace imubench::app
