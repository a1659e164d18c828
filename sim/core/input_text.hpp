#pragma once
// Text that comes from users (files, flags, requests) and goes back to them in messages. Three rules hold
// everywhere input is read: a file is read only up to a size budget (a model or program is never gigabytes,
// and /dev/zero must not hang a reader); a number in text is a plain decimal (no hex floats, no "nan" or
// "inf"); and anything echoed in a message is one line of bounded length, so a value containing a newline
// cannot forge a second "error:" line.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "sim/core/expected.hpp"

namespace rds {

// Budgets of the readers [bytes] (docs/model-format.md, docs/program-format.md).
inline constexpr size_t kMaxModelFileBytes = size_t{4} << 20;     // 4 MiB: a 64-joint model is ~40 KiB
inline constexpr size_t kMaxProgramFileBytes = size_t{16} << 20;  // 16 MiB: ~100 000 motions

// The contents of a regular file, pipe or device, at most max_bytes; `what` names it in errors ("model
// file"): "<path>: is a directory, not a model file", "<path>: larger than the 4 MiB a model file may have".
Expected<std::string> read_text_file(const std::string& path, size_t max_bytes, const std::string& what);

// A decimal number: optional sign, digits with an optional fraction, an optional exponent; spaces around are
// ignored. Refuses hex floats, "nan", "inf" and values beyond ±1.8e308 (nullopt); a denormal like 5e-324 is
// a number (range checks say whether it is a sensible one).
std::optional<double> parse_decimal(std::string_view text);

// `text` with control characters escaped (\n, \t, \r, \xNN; C1 controls and the Unicode line and paragraph
// separators as \uNNNN), each byte that is not part of a UTF-8 character as \xNN, and cut to max_bytes (with
// "…" after the cut, on a character boundary): valid UTF-8, safe to put on one line of a message. A message
// is at most kMaxMessageBytes (a 100 000-character key must not become a 100 000-character error line).
inline constexpr size_t kMaxMessageBytes = 1000;
std::string one_line(std::string_view text, size_t max_bytes = kMaxMessageBytes);

// Whether `text` is valid UTF-8 without control characters or line separators: what a name shown in
// listings, logs and reports (a job's, an identity) must be, so that one_line would leave it as it is.
bool one_line_text(std::string_view text);

// A file name of one folder that a client names (a server's model): 1..128 letters, digits, '-', '_', '.',
// not starting with '.' (no path, no "..", no hidden file).
bool plain_file_name(std::string_view name);

// A user's value as a message quotes it: "\"" + one_line(text, 80) + "\"".
std::string quoted_value(std::string_view text);

}  // namespace rds
