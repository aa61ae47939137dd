#include "src/io/json.hpp"

#include <fmt/format.h>

#include <cmath>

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
    out += std::isfinite(*d) ? fmt::format("{:.10g}", *d) : "null";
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

std::string Json::dump(int indent) const {
  std::string out;
  dump(out, indent, 0);
  return out + "\n";
}

}  // namespace ignis::io
