// storage/src/json_text.cpp: the strict parse, the readable dump, the checksum, finite-or-null.
#include "storage/json_text.h"

#include <cmath>
#include <cstdint>
#include <new>
#include <string>

#include "common/error.h"
#include "json_reader.h"

namespace storage {

using nlohmann::json;
using detail::checkNesting;
using detail::parseErrorText;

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

// ---- memory ----------------------------------------------------------------------------------------

/// An upper estimate of the memory json::parse needs for a document, counted by a SAX pass that keeps nothing:
/// every value 32 bytes (16, and up to as much again of a vector's spare capacity), every object member a map
/// node (about 96 bytes and its key), every string its bytes, and 16 bytes a value for the stack the library's
/// destructor flattens a document onto (it allocates, and cannot throw: run out of memory there, the process
/// aborts instead of reporting).
class DomBytes : public nlohmann::json_sax<json> {
public:
    std::size_t bytes = 0;
    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool string(string_t& text) override { return value(32 + text.size()); }
    bool binary(binary_t& data) override { return value(32 + data.size()); }
    bool start_object(std::size_t) override { return value(64); }
    bool key(string_t& text) override { return add(96 + text.size()); }
    bool end_object() override { return true; }
    bool start_array(std::size_t) override { return value(32); }
    bool end_array() override { return true; }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

private:
    bool value(std::size_t extra = 0) { return add(32 + 16 + extra); }
    bool add(std::size_t n)
    {
        bytes += n;
        return true;
    }
};

/// Throws std::bad_alloc, before the document is built, if the memory its parse needs cannot be had: once the
/// library's DOM is half built, running out of memory aborts the process in its destructor. The probe is address
/// space only (never touched), freed at once; a syntax error is left to the parse that reports it.
void reserveParseMemory(const std::string& text)
{
    DomBytes counter;
    if (!json::sax_parse(text, &counter, nlohmann::detail::input_format_t::json, false)) return;
    void* probe = ::operator new(counter.bytes, std::nothrow);
    if (probe == nullptr) throw std::bad_alloc();
    ::operator delete(probe);
}

} // namespace

json parseJsonText(const std::string& text, const std::string& source)
{
    checkNesting(text, source);
    reserveParseMemory(text);
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        throw common::Error(source + ": not valid JSON (truncated or corrupted?) at byte " + std::to_string(e.byte) +
                            ": " + parseErrorText(e));
    } catch (const json::exception& e) {
        throw common::Error(source + ": not valid JSON: " + parseErrorText(e));
    }
}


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

} // namespace storage
