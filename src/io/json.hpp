// A small JSON writer: enough for summary.json and critical.json, no parsing.
#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace ignis::io {

class Json {
 public:
  using Object = std::vector<std::pair<std::string, Json>>;  // keeps insertion order
  using Array = std::vector<Json>;

  Json() : v_(nullptr) {}
  Json(std::nullptr_t) : v_(nullptr) {}
  Json(bool b) : v_(b) {}
  Json(double d) : v_(d) {}
  Json(int i) : v_(static_cast<double>(i)) {}
  Json(long i) : v_(static_cast<double>(i)) {}
  Json(unsigned long i) : v_(static_cast<double>(i)) {}
  Json(const char* s) : v_(std::string(s)) {}
  Json(std::string s) : v_(std::move(s)) {}
  Json(const std::vector<double>& xs);
  Json(Object o) : v_(std::make_shared<Object>(std::move(o))) {}
  Json(Array a) : v_(std::make_shared<Array>(std::move(a))) {}
  template <class T>
  Json(const std::optional<T>& o) : Json() {
    if (o) *this = Json(*o);
  }

  // Sets key in an object (creating nested objects for dotted keys when `dotted`).
  void set(const std::string& key, Json value, bool dotted = false);
  std::string dump(int indent = 2) const;

  // Parses JSON text (RFC 8259 without \u escapes beyond ASCII); throws std::runtime_error
  // naming `where` and the offset on malformed input.
  static Json parse(const std::string& text, const std::string& where = "json");
  // Member access: a dotted path into nested objects ("drift.energy"); null if absent.
  const Json& at(const std::string& path) const;
  bool is_null() const { return std::holds_alternative<std::nullptr_t>(v_); }
  double number() const;       // throws unless a number
  bool boolean() const;        // throws unless a boolean
  const std::string& string() const;

 private:
  void dump(std::string& out, int indent, int depth) const;
  std::variant<std::nullptr_t, bool, double, std::string, std::shared_ptr<Object>,
               std::shared_ptr<Array>>
      v_;
};

}  // namespace ignis::io
