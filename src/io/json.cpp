#include "src/io/json.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace ignis::io {

Json::Json(const std::vector<double>& xs) {
  Array a;
  for (double x : xs) a.emplace_back(x);
  v_ = std::make_shared<Array>(std::move(a));
}

void Json::set(const std::string& key, Json value, bool dotted) {
  if (!std::holds_alternative<std::shared_ptr<Object>>(v_)) v_ = std::make_shared<Object>();
  auto& obj = *std::get<std::shared_ptr<Object>>(v_);
  const auto dot = dotted ? key.find('.') : std::string::npos;
  const std::string head = key.substr(0, dot);
  for (auto& [k, v] : obj) {
    if (k != head) continue;
    if (dot == std::string::npos) v = std::move(value);
    else v.set(key.substr(dot + 1), std::move(value), true);
    return;
  }
  if (dot == std::string::npos) {
    obj.emplace_back(head, std::move(value));
  } else {
    Json child(Object{});
    child.set(key.substr(dot + 1), std::move(value), true);
    obj.emplace_back(head, std::move(child));
  }
}

namespace {
std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) out += fmt::format("\\u{:04x}", ch);
        else out += ch;
    }
  }
  return out + "\"";
}
}  // namespace

void Json::dump(std::string& out, int indent, int depth) const {
  const std::string pad(static_cast<std::size_t>(indent * (depth + 1)), ' ');
  const std::string end_pad(static_cast<std::size_t>(indent * depth), ' ');
  if (std::holds_alternative<std::nullptr_t>(v_)) {
    out += "null";
  } else if (auto b = std::get_if<bool>(&v_)) {
    out += *b ? "true" : "false";
  } else if (auto d = std::get_if<double>(&v_)) {
    // JSON has no NaN or infinity: they are written as null rather than lost silently.
    out += std::isfinite(*d) ? fmt::format("{}", *d) : "null";  // shortest exact form
  } else if (auto s = std::get_if<std::string>(&v_)) {
    out += quote(*s);
  } else if (auto o = std::get_if<std::shared_ptr<Object>>(&v_)) {
    if ((*o)->empty()) { out += "{}"; return; }
    out += "{\n";
    for (std::size_t i = 0; i < (*o)->size(); ++i) {
      out += pad + quote((**o)[i].first) + ": ";
      (**o)[i].second.dump(out, indent, depth + 1);
      out += i + 1 < (*o)->size() ? ",\n" : "\n";
    }
    out += end_pad + "}";
  } else if (auto a = std::get_if<std::shared_ptr<Array>>(&v_)) {
    out += "[";
    for (std::size_t i = 0; i < (*a)->size(); ++i) {
      if (i) out += ", ";
      (**a)[i].dump(out, indent, depth + 1);
    }
    out += "]";
  }
}

namespace {

class Parser {
 public:
  Parser(const std::string& text, const std::string& where) : s_(text), where_(where) {}
  Json document() {
    Json v = value();
    skip();
    if (i_ != s_.size()) fail("trailing characters");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(fmt::format("{}: offset {}: {}", where_, i_, what));
  }
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool consume(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }
  void expect(char c) {
    if (!consume(c)) fail(fmt::format("expected '{}'", c));
  }
  bool literal(const char* word) {
    const std::size_t n = std::strlen(word);
    if (s_.compare(i_, n, word) != 0) return false;
    i_ += n;
    return true;
  }
  std::string string_body() {
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c == '\\') {
        if (i_ >= s_.size()) fail("unterminated escape");
        const char e = s_[i_++];
        switch (e) {
          case 'n': c = '\n'; break;
          case 't': c = '\t'; break;
          case 'r': c = '\r'; break;
          case 'b': c = '\b'; break;
          case 'f': c = '\f'; break;
          case 'u': {
            if (i_ + 4 > s_.size()) fail("short \\u escape");
            const long code = std::strtol(s_.substr(i_, 4).c_str(), nullptr, 16);
            i_ += 4;
            if (code > 0x7f) fail("non-ASCII \\u escape");
            c = static_cast<char>(code);
            break;
          }
          default: c = e;
        }
      }
      out += c;
    }
    if (i_ >= s_.size()) fail("unterminated string");
    ++i_;
    return out;
  }
  Json value() {
    skip();
    if (i_ >= s_.size()) fail("unexpected end");
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      Json obj(Json::Object{});
      if (consume('}')) return obj;
      do {
        skip();
        if (i_ >= s_.size() || s_[i_] != '"') fail("expected a key");
        ++i_;
        const std::string key = string_body();
        expect(':');
        obj.set(key, value());
      } while (consume(','));
      expect('}');
      return obj;
    }
    if (c == '[') {
      ++i_;
      Json::Array arr;
      if (consume(']')) return Json(std::move(arr));
      do arr.push_back(value());
      while (consume(','));
      expect(']');
      return Json(std::move(arr));
    }
    if (c == '"') {
      ++i_;
      return Json(string_body());
    }
    if (literal("true")) return Json(true);
    if (literal("false")) return Json(false);
    if (literal("null")) return Json(nullptr);
    char* end = nullptr;
    const double d = std::strtod(s_.c_str() + i_, &end);
    if (end == s_.c_str() + i_) fail("expected a value");
    i_ = static_cast<std::size_t>(end - s_.c_str());
    return Json(d);
  }
  const std::string& s_;
  std::string where_;
  std::size_t i_ = 0;
};

}  // namespace

Json Json::parse(const std::string& text, const std::string& where) {
  return Parser(text, where).document();
}

const Json& Json::at(const std::string& path) const {
  static const Json null_value;
  const auto dot = path.find('.');
  const std::string head = path.substr(0, dot);
  const auto* obj = std::get_if<std::shared_ptr<Object>>(&v_);
  if (!obj) return null_value;
  for (const auto& [k, v] : **obj)
    if (k == head) return dot == std::string::npos ? v : v.at(path.substr(dot + 1));
  return null_value;
}

double Json::number() const {
  if (const auto* d = std::get_if<double>(&v_)) return *d;
  throw std::runtime_error("JSON: expected a number");
}

bool Json::boolean() const {
  if (const auto* b = std::get_if<bool>(&v_)) return *b;
  throw std::runtime_error("JSON: expected true or false");
}

const std::string& Json::string() const {
  if (const auto* s = std::get_if<std::string>(&v_)) return *s;
  throw std::runtime_error("JSON: expected a string");
}

std::string Json::dump(int indent) const {
  std::string out;
  dump(out, indent, 0);
  return out + "\n";
}

}  // namespace ignis::io
