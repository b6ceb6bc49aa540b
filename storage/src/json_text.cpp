// storage/src/json_text.cpp: the strict parse (strictjson's), the readable dump, the checksum, finite-or-null.
#include "storage/json_text.h"

#include <cmath>
#include <cstdint>
#include <string>

#include "strictjson/reader.h"

namespace storage {

using nlohmann::json;

namespace {

// ---- readable output -----------------------------------------------------------------------------

/// A container holding only scalars (or empty containers) fits on one line.
bool isLeafContainer(const json& j)
{
    for (const auto& value : j) {
        if (value.is_structured() && !value.empty()) return false;
    }
    return true;
}

void writeReadable(const json& j, int indent, std::string& out)
{
    constexpr std::size_t kLineWidth = 110;
    const auto scalar = [](const json& v) { return v.dump(-1, ' ', false, json::error_handler_t::replace); };
    if (!j.is_structured() || j.empty()) {
        out += scalar(j);
        return;
    }
    const bool object = j.is_object();
    if (isLeafContainer(j)) {
        std::string line = object ? "{" : "[";
        bool first = true;
        for (auto it = j.begin(); it != j.end(); ++it) {
            line += first ? "" : ", ";
            first = false;
            if (object) line += scalar(json(it.key())) + ": ";
            line += scalar(*it);
        }
        line += object ? "}" : "]";
        if (line.size() + static_cast<std::size_t>(indent) <= kLineWidth) {
            out += line;
            return;
        }
    }
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    out += object ? "{\n" : "[\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
        out += first ? "" : ",\n";
        first = false;
        out += pad;
        if (object) out += scalar(json(it.key())) + ": ";
        writeReadable(*it, indent + 2, out);
    }
    out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + (object ? "}" : "]");
}

}  // namespace

json parseJsonText(const std::string& text, const std::string& source) { return strictjson::parse(text, source); }

std::uint64_t fnv1a64(const std::string& bytes)
{
    std::uint64_t hash = 0xcbf29ce484222325ULL;
    for (const char c : bytes) {
        hash ^= static_cast<unsigned char>(c);
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

std::string dumpReadable(const json& document)
{
    std::string out;
    writeReadable(document, 0, out);
    out += "\n";
    return out;
}

json finiteOrNull(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

}  // namespace storage
