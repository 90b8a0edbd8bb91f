#pragma once
// A small strict JSON reader (RFC 8259) for the tests: parses a document into a tree, or says where it is invalid.
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace wbl::campaign::test {

struct Json {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject } type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<Json> array;
  std::map<std::string, Json> object;
  /// The member `key` of an object (a null value when absent).
  [[nodiscard]] const Json& operator[](const std::string& key) const;
};

/// false + *error (with the byte offset) unless `text` is exactly one JSON value with optional white space.
[[nodiscard]] bool parse_json(const std::string& text, Json& out, std::string* error);

}  // namespace wbl::campaign::test
