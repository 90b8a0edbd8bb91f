#include "json_check.hpp"

#include <cctype>
#include <cstdlib>

namespace wbl::campaign::test {
namespace {

struct Reader {
  const std::string& s;
  std::size_t i = 0;
  std::string error;

  bool fail(const std::string& what) {
    if (error.empty()) error = what + " at byte " + std::to_string(i);
    return false;
  }
  void space() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) ++i;
  }
  bool literal(const char* word) {
    const std::string w(word);
    if (s.compare(i, w.size(), w) != 0) return fail("expected " + w);
    i += w.size();
    return true;
  }
  bool string(std::string& out) {
    if (i >= s.size() || s[i] != '"') return fail("expected a string");
    ++i;
    while (i < s.size() && s[i] != '"') {
      const auto c = static_cast<unsigned char>(s[i]);
      if (c < 0x20) return fail("control character in a string");
      if (c == '\\') {
        if (++i >= s.size()) return fail("unfinished escape");
        const char e = s[i];
        if (e == 'u') {
          for (int k = 1; k <= 4; ++k) {
            if (i + static_cast<std::size_t>(k) >= s.size() || !std::isxdigit(static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]))) {
              return fail("bad \\u escape");
            }
          }
          out += '?';
          i += 4;
        } else if (std::string("\"\\/bfnrt").find(e) == std::string::npos) {
          return fail("bad escape");
        } else {
          out += e;
        }
      } else {
        out += static_cast<char>(c);
      }
      ++i;
    }
    if (i >= s.size()) return fail("unterminated string");
    ++i;
    return true;
  }
  bool number(double& out) {
    const std::size_t start = i;
    auto digits = [&] {
      const std::size_t d = i;
      while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
      return i > d;
    };
    if (i < s.size() && s[i] == '-') ++i;
    if (i < s.size() && s[i] == '0') {
      ++i;
    } else if (!digits()) {
      return fail("bad number");
    }
    if (i < s.size() && s[i] == '.') {
      ++i;
      if (!digits()) return fail("bad fraction");
    }
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
      ++i;
      if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
      if (!digits()) return fail("bad exponent");
    }
    out = std::strtod(s.substr(start, i - start).c_str(), nullptr);
    return true;
  }
  bool value(Json& v, int depth) {
    if (depth > 64) return fail("nested too deep");
    space();
    if (i >= s.size()) return fail("expected a value");
    const char c = s[i];
    if (c == '{') {
      v.type = Json::Type::kObject;
      ++i;
      space();
      if (i < s.size() && s[i] == '}') return ++i, true;
      for (;;) {
        space();
        std::string key;
        if (!string(key)) return false;
        space();
        if (i >= s.size() || s[i] != ':') return fail("expected ':'");
        ++i;
        if (v.object.count(key) != 0) return fail("duplicate key " + key);
        if (!value(v.object[key], depth + 1)) return false;
        space();
        if (i < s.size() && s[i] == ',') {
          ++i;
          continue;
        }
        if (i < s.size() && s[i] == '}') return ++i, true;
        return fail("expected ',' or '}'");
      }
    }
    if (c == '[') {
      v.type = Json::Type::kArray;
      ++i;
      space();
      if (i < s.size() && s[i] == ']') return ++i, true;
      for (;;) {
        v.array.emplace_back();
        if (!value(v.array.back(), depth + 1)) return false;
        space();
        if (i < s.size() && s[i] == ',') {
          ++i;
          continue;
        }
        if (i < s.size() && s[i] == ']') return ++i, true;
        return fail("expected ',' or ']'");
      }
    }
    if (c == '"') return v.type = Json::Type::kString, string(v.string);
    if (c == 't' || c == 'f') {
      v.type = Json::Type::kBool;
      v.boolean = c == 't';
      return literal(c == 't' ? "true" : "false");
    }
    if (c == 'n') return v.type = Json::Type::kNull, literal("null");
    v.type = Json::Type::kNumber;
    return number(v.number);
  }
};

}  // namespace

const Json& Json::operator[](const std::string& key) const {
  static const Json kNull{};
  const auto it = object.find(key);
  return it == object.end() ? kNull : it->second;
}

bool parse_json(const std::string& text, Json& out, std::string* error) {
  Reader r{text, 0, {}};
  out = Json{};
  bool ok = r.value(out, 0);
  r.space();
  if (ok && r.i != text.size()) ok = r.fail("text after the value");
  if (!ok && error) *error = r.error;
  return ok;
}

}  // namespace wbl::campaign::test
