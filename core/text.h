// The number forms every reader accepts (scenario and suite files, --set, planner options, the command
// line), and the one-line rule of error messages.
#pragma once

#include <cstdint>
#include <string>

namespace vsplan {

// A finite decimal number, the YAML 1.2 core-schema form [-+]? (D+ [. D*] | . D+) ([eE] [-+]? D+) and nothing
// else: no hexadecimal (0x280, 0x1p3), octal (0o17), '_' separators, spaces, inf / nan spellings, and no
// value that overflows a double or underflows into its subnormal range (|v| < 2.2e-308, except 0).
// On failure *problem is "expected a number, got 'abc'" (with a note for 0x / 0o / 0b forms) or another phrase
// naming the text.
bool ParseDecimal(const std::string& text, double* out, std::string* problem);

// A decimal integer in [lo, hi]: digits with an optional sign, or an integral decimal number ("1e6", "20.0").
// *problem names the range and the text when it is outside.
bool ParseDecimalInteger(const std::string& text, long long lo, long long hi, long long* out,
                         std::string* problem);

// An unsigned 64-bit decimal integer: digits only (no sign), at most 18446744073709551615.
bool ParseUnsigned64(const std::string& text, std::uint64_t* out, std::string* problem);

// A double in the shortest decimal form that reads back (strtod, ParseDecimal) as the very same double
// (std::to_chars, e.g. "0.1", "1e+22", "4.9406564584124654e-324"), or "" for NaN and the infinities (the empty
// cell of the CSV files). The number form of every CSV file written.
std::string ShortestNumber(double v);
// The same appended to *out (no temporary string: the writers of long CSV files use it).
void AppendShortestNumber(double v, std::string* out);

// `text` made one line: every control character (newline, carriage return, tab, the other bytes below 0x20,
// and 0x7f) written as an escape (\n, \r, \t, \xHH). Other bytes are kept. Idempotent (a backslash is kept
// as it is). Every error message that may carry text from the input goes through it.
std::string OneLineMessage(const std::string& text);

}  // namespace vsplan
