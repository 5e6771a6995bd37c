// The one rule for a name that becomes part of a path: a scenario's name
// (results/NAME), a test's name (OUT/NAME, OUT/specs/NAME.json, a record's
// FILE_NAME.brr). Such a name must be one plain path component, so that
// joined to its folder it stays inside it.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace breccia {

/// Longest name, bytes: a file system allows 255 a component, and a
/// scenario's name gets "-quick", a test's ".json" added.
inline constexpr std::size_t kMaxPathNameBytes = 200;

/// Why `name` cannot be one component of a path, in words, or "" if it can:
/// empty, longer than kMaxPathNameBytes, "." alone, holding '/' or '\\',
/// "..", or a control character (bytes 0-31, 127).
std::string path_name_fault(std::string_view name);

/// The message for a refused name: `KEY = "NAME" cannot name a folder or
/// file: FAULT (...the rule...)`, the name quoted with its control characters escaped.
std::string path_name_error(std::string_view key, std::string_view name, const std::string& fault);

/// FOLDER/NAME (NAME for an empty FOLDER), after checking NAME by the rule; throws std::invalid_argument
/// with path_name_error(key, name) when it breaks it.
std::string path_in(const std::string& folder, std::string_view name, std::string_view key);

}  // namespace breccia
