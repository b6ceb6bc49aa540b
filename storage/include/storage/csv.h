// storage/csv.h: the project's CSV dialect: fields split and quoted by RFC 4180, numbers as formatNumber writes them.
#pragma once

#include <string>
#include <vector>

namespace storage {

/// A number as the project's CSV and summaries write it: "%.12g", "nan" / "inf" / "-inf" if not finite.
std::string formatNumber(double value);

/// Parses what formatNumber writes ("%.12g", "nan", "inf", "-inf"); anything else (empty, spaces, trailing
/// text) throws common::Error "<where>: expected a number, got '<text>'".
double parseNumber(const std::string& text, const std::string& where);

/// `text` as one CSV field: unchanged unless it holds a comma, a double quote, CR or LF, then in double
/// quotes with each quote doubled (RFC 4180).
std::string csvField(const std::string& text);

/// The fields of one CSV record by RFC 4180: a quoted field may hold commas, line breaks and doubled quotes;
/// "a,,b," gives four fields. A stray or unterminated quote throws common::Error naming `where`.
std::vector<std::string> splitCsvLine(const std::string& line, const std::string& where);

/// One record of a CSV text.
struct CsvRecord {
    int line = 0;                     ///< 1-based line number where the record starts
    std::vector<std::string> fields;  ///< splitCsvLine's fields
};

/// The records of a CSV text, header included, split at line breaks outside quotes ("\n" or "\r\n");
/// empty lines are skipped. Errors name `source` and the line.
std::vector<CsvRecord> readCsvRecords(const std::string& text, const std::string& source);

}  // namespace storage
