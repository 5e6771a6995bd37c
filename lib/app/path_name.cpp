#include "app/path_name.hpp"

#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace breccia {

std::string path_name_fault(std::string_view name) {
  if (name.empty()) return "it is empty";
  if (name.size() > kMaxPathNameBytes)
    return "it is " + std::to_string(name.size()) + " bytes long (at most " + std::to_string(kMaxPathNameBytes) + ")";
  if (name == ".") return "it is \".\" (the folder itself)";
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '/' || c == '\\') return std::string("it holds a path separator '") + c + "'";
    if (u < 32 || u == 127) {
      char b[64];
      std::snprintf(b, sizeof b, "it holds a control character (byte 0x%02x)", u);
      return b;
    }
  }
  if (name.find("..") != std::string_view::npos) return "it holds \"..\"";
  return {};
}

std::string path_name_error(std::string_view key, std::string_view name, const std::string& fault) {
  // JSON quoting escapes control characters (and bytes that are not UTF-8).
  const std::string quoted =
      nlohmann::json(std::string(name)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return std::string(key) + " = " + quoted + " cannot name a folder or file: " + fault +
         " (a name is one path component: not empty, no '/' or '\\', no \"..\", no control characters)";
}

std::string path_in(const std::string& folder, std::string_view name, std::string_view key) {
  const std::string fault = path_name_fault(name);
  if (!fault.empty()) throw std::invalid_argument(path_name_error(key, name, fault));
  return folder.empty() ? std::string(name) : folder + "/" + std::string(name);
}

}  // namespace breccia
