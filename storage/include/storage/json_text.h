// storage/json_text.h: JSON text as every file of the project reads and writes it: the strict parse with a
// nesting limit, the readable dump, the FNV-1a checksum, and finite numbers or null.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "strictjson/reader.h"

namespace storage {

/// Deepest nesting of lists and objects any file of the project may have (strictjson::kMaxJsonDepth).
inline constexpr int kMaxJsonDepth = strictjson::kMaxJsonDepth;

/// Parses JSON text strictly (strictjson::parse: one document, nesting at most kMaxJsonDepth, no key twice in an
/// object); a syntax error names SOURCE, the byte and line, as a truncated or corrupted file would show, and a
/// repeated key its key path.
nlohmann::json parseJsonText(const std::string& text, const std::string& source);

/// FNV-1a 64-bit hash, the project's checksum.
std::uint64_t fnv1a64(const std::string& bytes);

/// Indented JSON text with every container of scalars (a synapse, a shape, a list of numbers) on one line,
/// ending in a newline: what saveController / saveLayer write, and readable for manifests. Numbers are
/// printed exactly as dump() prints them, so they read back bit-identically.
std::string dumpReadable(const nlohmann::json& document);

/// `value` as a JSON number, or null if it is NaN or infinite (JSON has neither; readers take null as NaN).
nlohmann::json finiteOrNull(double value);

}  // namespace storage
