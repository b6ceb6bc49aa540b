// storage/src/csv.cpp: CSV fields (RFC 4180) and the project's number format.
#include "storage/csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "common/error.h"
#include "common/number_text.h"

namespace storage {

std::string formatNumber(double value) { return common::significantOrWord(value, 12); }

double parseNumber(const std::string& text, const std::string& where)
{
    if (text == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (text == "inf") return std::numeric_limits<double>::infinity();
    if (text == "-inf") return -std::numeric_limits<double>::infinity();
    // strtod alone would also take spaces, hex floats and "infinity"; "%.12g" writes only these characters.
    const bool plain = !text.empty() && text.find_first_not_of("0123456789+-.eE") == std::string::npos;
    if (plain) {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end == text.c_str() + text.size()) return value;
    }
    throw common::Error(where + ": expected a number, got '" + text + "'");
}

std::string csvField(const std::string& text)
{
    if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) {
        if (c == '"') quoted += '"';
        quoted += c;
    }
    return quoted + "\"";
}

std::vector<std::string> splitCsvLine(const std::string& line, const std::string& where)
{
    std::vector<std::string> fields(1);
    std::size_t i = 0;
    while (i <= line.size()) {
        std::string& field = fields.back();
        if (i < line.size() && line[i] == '"') {
            // A quoted field runs to the next quote not doubled; only a comma or the end may follow it.
            ++i;
            for (;;) {
                if (i >= line.size()) throw common::Error(where + ": unterminated quoted field");
                if (line[i] == '"') {
                    if (i + 1 < line.size() && line[i + 1] == '"') {
                        field += '"';
                        i += 2;
                        continue;
                    }
                    ++i;
                    break;
                }
                field += line[i++];
            }
            if (i < line.size() && line[i] != ',')
                throw common::Error(where + ": text after a quoted field (column " + std::to_string(i + 1) + ")");
        } else {
            while (i < line.size() && line[i] != ',') {
                if (line[i] == '"')
                    throw common::Error(where + ": a quote inside an unquoted field (column " + std::to_string(i + 1) +
                                        ")");
                field += line[i++];
            }
        }
        if (i >= line.size()) break;
        ++i;  // the comma
        fields.emplace_back();
    }
    return fields;
}

std::vector<CsvRecord> readCsvRecords(const std::string& text, const std::string& source)
{
    std::vector<CsvRecord> records;
    int line = 1;
    std::size_t start = 0;
    while (start < text.size()) {
        // The record ends at the first line break outside quotes (a doubled quote toggles twice).
        std::size_t end = start;
        bool quoted = false;
        int breaks = 0;
        while (end < text.size() && (quoted || text[end] != '\n')) {
            if (text[end] == '"') quoted = !quoted;
            if (text[end] == '\n') ++breaks;
            ++end;
        }
        std::string record = text.substr(start, end - start);
        if (!record.empty() && record.back() == '\r') record.pop_back();
        if (!record.empty()) records.push_back({line, splitCsvLine(record, source + ":" + std::to_string(line))});
        line += breaks + 1;
        start = end + 1;
    }
    return records;
}

}  // namespace storage
