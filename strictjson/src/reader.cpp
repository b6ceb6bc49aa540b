// strictjson/src/reader.cpp: objects checked against their keys, typed values, and the messages they fail with.
#include "strictjson/reader.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace strictjson {

void Reader::fail(const std::string& path, const std::string& what) const
{
    throw common::Error((m_source.empty() ? "" : m_source + ": ") + (path.empty() ? "" : path + ": ") + what);
}

Object::Object(const Reader& reader, const json& j, std::string path, std::initializer_list<const char*> keys)
    : m_reader(reader), m_json(j), m_path(std::move(path))
{
    if (!j.is_object()) m_reader.fail(m_path, "expected an object, got " + describe(j));
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& key = it.key();
        bool known = false;
        for (const char* k : keys) known = known || key == k;
        if (known) continue;
        // At the top of a document, a file of another kind is named as such, not by its first foreign key.
        if (m_path.empty() && !m_reader.kind().empty() && m_reader.kindOf() != nullptr) {
            const std::string kind = m_reader.kindOf()(j);
            if (!kind.empty() && kind != m_reader.kind())
                m_reader.fail("", "this is " + kind + "; expected " + m_reader.kind());
        }
        std::string list;
        for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
        m_reader.fail(child(m_path, key), "unknown key; expected one of " + list);
    }
}

const json* Object::find(const char* key) const
{
    const auto it = m_json.find(key);
    return it == m_json.end() ? nullptr : &*it;
}

const json& Object::require(const char* key) const
{
    const json* value = find(key);
    if (value == nullptr) m_reader.fail(child(m_path, key), "missing key");
    return *value;
}

std::string child(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string item(const std::string& path, std::size_t index) { return path + "[" + std::to_string(index) + "]"; }

/// A short rendering of what was found, for "expected X, got Y".
std::string describe(const json& j)
{
    if (j.is_object()) return "an object";
    if (j.is_array()) return "a list";
    if (j.is_null()) return "null";
    // Only a document built in code can hold these (the parser refuses 1e999); dump() would print null.
    if (j.is_number_float() && std::isnan(j.get<double>())) return "NaN";
    if (j.is_number_float() && std::isinf(j.get<double>())) return j.get<double>() > 0 ? "infinity" : "-infinity";
    std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
    if (text.size() > 60) text = text.substr(0, 57) + "...";
    return text;
}

std::int64_t asInt64(const Reader& r, const json& j, const std::string& path, std::int64_t lo, std::int64_t hi)
{
    const std::string expected = "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
    if (j.is_number_unsigned()) {
        const auto value = j.get<std::uint64_t>();
        // JSON's 0 and up arrive unsigned: below a positive `lo` is out of range too.
        if (hi < 0 || value > static_cast<std::uint64_t>(hi) || (lo > 0 && value < static_cast<std::uint64_t>(lo)))
            r.fail(path, expected + ", got " + describe(j));
        return static_cast<std::int64_t>(value);
    }
    if (j.is_number_integer()) {
        const auto value = j.get<std::int64_t>();
        if (value < lo || value > hi) r.fail(path, expected + ", got " + describe(j));
        return value;
    }
    if (j.is_number_float()) {
        // 50.0 is accepted as 50; 1.5 and 1e300 are not.
        const double value = j.get<double>();
        if (!std::isfinite(value) || value != std::floor(value) || std::fabs(value) >= 9.0e18 ||
            value < static_cast<double>(lo) || value > static_cast<double>(hi)) {
            r.fail(path, expected + ", got " + describe(j));
        }
        return static_cast<std::int64_t>(value);
    }
    r.fail(path, expected + ", got " + describe(j));
}

int asInt(const Reader& r, const json& j, const std::string& path, int lo, int hi)
{
    return static_cast<int>(asInt64(r, j, path, lo, hi));
}

std::uint64_t asUint64(const Reader& r, const json& j, const std::string& path)
{
    if (j.is_number_unsigned()) return j.get<std::uint64_t>();
    if (j.is_number_integer() && j.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(j.get<std::int64_t>());
    r.fail(path, "expected an unsigned 64-bit integer, got " + describe(j));
}

double asDouble(const Reader& r, const json& j, const std::string& path)
{
    if (!j.is_number()) r.fail(path, "expected a number, got " + describe(j));
    const double value = j.get<double>();
    if (!std::isfinite(value)) r.fail(path, "expected a finite number, got " + describe(j));
    return value;
}

/// JSON has no NaN: a non-finite result is written as null and read back as NaN.
double asNullableDouble(const Reader& r, const json& j, const std::string& path)
{
    if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!j.is_number()) r.fail(path, "expected a number or null, got " + describe(j));
    return j.get<double>();
}

bool asBool(const Reader& r, const json& j, const std::string& path)
{
    if (!j.is_boolean()) r.fail(path, "expected true or false, got " + describe(j));
    return j.get<bool>();
}

std::string asString(const Reader& r, const json& j, const std::string& path)
{
    if (!j.is_string()) r.fail(path, "expected a string, got " + describe(j));
    return j.get<std::string>();
}

const json& asList(const Reader& r, const json& j, const std::string& path, std::size_t maxEntries)
{
    if (!j.is_array()) r.fail(path, "expected a list, got " + describe(j));
    if (j.size() > maxEntries) {
        r.fail(path, "expected at most " + std::to_string(maxEntries) + " entries, got " + std::to_string(j.size()));
    }
    return j;
}

std::vector<std::string> asStringList(const Reader& r, const json& j, const std::string& path, std::size_t maxEntries)
{
    std::vector<std::string> out;
    const json& list = asList(r, j, path, maxEntries);
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back(asString(r, list[i], item(path, i)));
    return out;
}

// Optional fields: an absent key leaves the default in place.
void read(const Object& o, const char* key, int& out, int lo, int hi)
{
    if (const json* j = o.find(key)) out = asInt(o.reader(), *j, o.path(key), lo, hi);
}
void read(const Object& o, const char* key, std::int64_t& out)
{
    if (const json* j = o.find(key)) {
        out = asInt64(o.reader(), *j, o.path(key), std::numeric_limits<std::int64_t>::min(),
                      std::numeric_limits<std::int64_t>::max());
    }
}
void read(const Object& o, const char* key, std::uint64_t& out)
{
    if (const json* j = o.find(key)) out = asUint64(o.reader(), *j, o.path(key));
}
void read(const Object& o, const char* key, double& out)
{
    if (const json* j = o.find(key)) out = asDouble(o.reader(), *j, o.path(key));
}
void readNullable(const Object& o, const char* key, double& out)
{
    if (const json* j = o.find(key)) out = asNullableDouble(o.reader(), *j, o.path(key));
}
void read(const Object& o, const char* key, bool& out)
{
    if (const json* j = o.find(key)) out = asBool(o.reader(), *j, o.path(key));
}
void read(const Object& o, const char* key, std::string& out)
{
    if (const json* j = o.find(key)) out = asString(o.reader(), *j, o.path(key));
}
void read(const Object& o, const char* key, std::vector<std::string>& out)
{
    if (const json* j = o.find(key)) out = asStringList(o.reader(), *j, o.path(key));
}

/// "\"a\" or \"b\"", or "one of \"a\", \"b\", \"c\"".
std::string quotedChoices(const char* const* names, std::size_t count)
{
    std::string out = count > 2 ? "one of " : "";
    for (std::size_t i = 0; i < count; ++i) {
        if (i > 0) out += count == 2 ? " or " : ", ";
        // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "\"" + std::string(...).
        out += '"';
        out += names[i];
        out += '"';
    }
    return out;
}

}  // namespace strictjson
