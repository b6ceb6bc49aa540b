// strictjson/reader.h: the one strict JSON reader every file format of the project is read with: the parse (nesting
// limit, memory probe, duplicate keys refused), objects checked against their keys, and typed values. Errors read
// "SOURCE: key.path: what was expected, got what", in the project's words (no JSON library text reaches a user).
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace strictjson {

using json = nlohmann::json;

/// Deepest nesting of lists and objects any file of the project may have (the deepest real one, a controller file's
/// embedded experiment, has 7): deeper text is refused before it is parsed, since the JSON library's copy,
/// comparison and dump recurse once per level.
inline constexpr int kMaxJsonDepth = 64;

/// Parses JSON text strictly: one document, nesting at most kMaxJsonDepth, no key twice in one object (JSON
/// libraries keep one of the two silently). Errors name SOURCE and the byte, or the key path of a repeated key
/// ("SOURCE: stages[0].name: key given twice; expected each key once").
json parse(const std::string& text, const std::string& source);

/// Who wrote what is read. A user's file (an experiment, a world profile, --set) is held to today's keys; a file
/// this tool wrote (a manifest, a controller or layer file, a checkpoint, batch settings) may be older than a
/// key's retirement, and a retired key in it is skipped.
enum class Writer {
    User,  ///< a retired key is refused, naming where its value lives now
    Tool,  ///< a retired key is skipped: its value was never used
};

/// The source being read (a file name, "--set ...") and the error format "SOURCE: path: what".
class Reader {
public:
    /// What kind of file a document is ("a controller file"), empty if none known: lets Object name a file of
    /// another kind as such rather than by its first unknown key.
    using KindOf = std::string (*)(const json&);

    explicit Reader(std::string source, Writer writer = Writer::User) : m_source(std::move(source)), m_writer(writer) {}
    /// `kind`: what the source should be, in kindOf's words ("an experiment file").
    Reader(std::string source, Writer writer, std::string kind, KindOf kindOfDocument)
        : m_source(std::move(source)), m_writer(writer), m_kind(std::move(kind)), m_kindOf(kindOfDocument)
    {}

    /// Throws common::Error "SOURCE: path: what" (no path part when `path` is empty, no source part when the
    /// source is empty).
    [[noreturn]] void fail(const std::string& path, const std::string& what) const;

    const std::string& source() const { return m_source; }
    Writer writer() const { return m_writer; }
    const std::string& kind() const { return m_kind; }  ///< empty: not checked
    KindOf kindOf() const { return m_kindOf; }          ///< nullptr: not checked

private:
    std::string m_source;
    Writer m_writer;
    std::string m_kind;
    KindOf m_kindOf = nullptr;
};

/// "path.key", or "key" at the top level.
std::string child(const std::string& path, const std::string& key);
/// "path[index]".
std::string item(const std::string& path, std::size_t index);
/// A short rendering of what was found, for "expected X, got Y".
std::string describe(const json& j);
/// "\"a\" or \"b\"", or "one of \"a\", \"b\", \"c\"".
std::string quotedChoices(const char* const* names, std::size_t count);

/// An object whose keys were checked against the allowed list on construction (an unknown key fails,
/// naming the key path and the allowed keys).
class Object {
public:
    Object(const Reader& reader, const json& j, std::string path, std::initializer_list<const char*> keys);

    /// The value at `key`, or nullptr when absent.
    const json* find(const char* key) const;
    /// The value at `key`; fails with "missing key" when absent.
    const json& require(const char* key) const;

    std::string path(const char* key) const { return child(m_path, key); }
    const std::string& path() const { return m_path; }
    const Reader& reader() const { return m_reader; }

private:
    const Reader& m_reader;
    const json& m_json;
    std::string m_path;
};

/// Typed values: a wrong type or a value out of range fails naming the path and what was expected.
std::int64_t asInt64(const Reader& r, const json& j, const std::string& path, std::int64_t lo, std::int64_t hi);
int asInt(const Reader& r, const json& j, const std::string& path, int lo = std::numeric_limits<int>::min(),
          int hi = std::numeric_limits<int>::max());
std::uint64_t asUint64(const Reader& r, const json& j, const std::string& path);
/// A finite number.
double asDouble(const Reader& r, const json& j, const std::string& path);
/// JSON has no NaN: a non-finite result is written as null and read back as NaN.
double asNullableDouble(const Reader& r, const json& j, const std::string& path);
bool asBool(const Reader& r, const json& j, const std::string& path);
std::string asString(const Reader& r, const json& j, const std::string& path);
/// A list of at most `maxEntries` entries.
const json& asList(const Reader& r, const json& j, const std::string& path, std::size_t maxEntries);
/// A list of at most `maxEntries` strings.
std::vector<std::string> asStringList(const Reader& r, const json& j, const std::string& path,
                                      std::size_t maxEntries = 1000);

// Optional fields: an absent key leaves the default in place.
void read(const Object& o, const char* key, int& out, int lo = std::numeric_limits<int>::min(),
          int hi = std::numeric_limits<int>::max());
void read(const Object& o, const char* key, std::int64_t& out);
void read(const Object& o, const char* key, std::uint64_t& out);
void read(const Object& o, const char* key, double& out);
void readNullable(const Object& o, const char* key, double& out);
void read(const Object& o, const char* key, bool& out);
void read(const Object& o, const char* key, std::string& out);
void read(const Object& o, const char* key, std::vector<std::string>& out);

}  // namespace strictjson
