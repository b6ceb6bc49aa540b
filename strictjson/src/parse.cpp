// strictjson/src/parse.cpp: the strict parse: nesting limit, memory probe and duplicate keys, before the document
// is built; errors in the project's words.
#include "strictjson/reader.h"

#include <new>
#include <set>
#include <string>
#include <vector>

#include "common/error.h"

namespace strictjson {

namespace {

/// Refuses text nested deeper than kMaxJsonDepth, scanning brackets outside strings without parsing. The
/// parser itself is iterative, but copying, comparing and dumping a document recurse once per level, so
/// "[[[[...]]]]" of a few hundred kilobytes would otherwise overflow the stack after the parse.
void checkNesting(const std::string& text, const std::string& prefix)
{
    int depth = 0;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\')
                ++i;
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth) {
                throw common::Error(prefix + "nested deeper than " + std::to_string(kMaxJsonDepth) +
                                    " levels of lists and objects at byte " + std::to_string(i + 1) +
                                    " (no file of this project is)");
            }
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
}

/// One pass over the text that keeps no document: it finds a key given twice in one object (nlohmann keeps the
/// last silently, so a typo'd copy of a key would override the first without a word), with its key path, and
/// counts an upper estimate of the memory json::parse will need: every value 32 bytes (16, and up to as much
/// again of a vector's spare capacity), every object member a map node (about 96 bytes and its key), every string
/// its bytes, and 16 bytes a value for the stack the library's destructor flattens a document onto (it allocates
/// and cannot throw: run out of memory there, the process aborts instead of reporting).
class Prepass : public nlohmann::json_sax<json> {
public:
    std::size_t bytes = 0;
    std::string duplicate;  ///< the key path of the first key given twice; empty if none

    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool string(string_t& text) override { return value(32 + text.size()); }
    bool binary(binary_t& data) override { return value(32 + data.size()); }
    bool start_object(std::size_t) override
    {
        const std::string path = elementPath();
        value(64);
        m_frames.push_back(Frame{path, false, 0, {}, {}});
        return true;
    }
    bool key(string_t& text) override
    {
        Frame& frame = m_frames.back();
        if (!frame.keys.insert(text).second) {
            duplicate = child(frame.path, text);
            return false;
        }
        frame.key = text;
        return add(96 + text.size());
    }
    bool end_object() override { return pop(); }
    bool start_array(std::size_t) override
    {
        const std::string path = elementPath();
        value(32);
        m_frames.push_back(Frame{path, true, 0, {}, {}});
        return true;
    }
    bool end_array() override { return pop(); }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

private:
    struct Frame {
        std::string path;
        bool array = false;
        std::size_t index = 0;       // array: the next element's
        std::string key;             // object: the current member's
        std::set<std::string> keys;  // object: the keys seen
    };
    std::vector<Frame> m_frames;

    /// The path of the value starting now (an object or a list: its members' paths begin with it).
    std::string elementPath() const
    {
        if (m_frames.empty()) return "";
        const Frame& frame = m_frames.back();
        return frame.array ? item(frame.path, frame.index) : child(frame.path, frame.key);
    }
    bool value(std::size_t extra = 0)
    {
        if (!m_frames.empty() && m_frames.back().array) ++m_frames.back().index;
        return add(32 + 16 + extra);
    }
    bool add(std::size_t n)
    {
        bytes += n;
        return true;
    }
    bool pop()
    {
        m_frames.pop_back();
        return true;
    }
};

/// A JSON library message without its "[json.exception...] " prefix.
std::string libraryText(const json::exception& e)
{
    const std::string what = e.what();
    const auto end = what.find("] ");
    return end == std::string::npos ? what : what.substr(end + 2);
}

}  // namespace

json parse(const std::string& text, const std::string& source)
{
    const std::string prefix = source.empty() ? "" : source + ": ";
    checkNesting(text, prefix);
    Prepass prepass;
    const bool whole = json::sax_parse(text, &prepass, nlohmann::detail::input_format_t::json, false);
    if (!prepass.duplicate.empty())
        throw common::Error(prefix + prepass.duplicate + ": key given twice; expected each key once");
    // Throws std::bad_alloc, before the document is built, if the memory its parse needs cannot be had: once the
    // library's DOM is half built, running out of memory aborts the process in its destructor. The probe is address
    // space only (never touched), freed at once; a syntax error is left to the parse that reports it.
    if (whole) {
        void* probe = ::operator new(prepass.bytes, std::nothrow);
        if (probe == nullptr) throw std::bad_alloc();
        ::operator delete(probe);
    }
    try {
        return json::parse(text);
    } catch (const json::parse_error& e) {
        throw common::Error(prefix + "not valid JSON (truncated or corrupted?) at byte " + std::to_string(e.byte) +
                            ": " + libraryText(e));
    } catch (const json::exception& e) {
        throw common::Error(prefix + "not valid JSON: " + libraryText(e));
    }
}

}  // namespace strictjson
