#include "sim/core/input_text.hpp"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace rds {

Expected<std::string> read_text_file(const std::string& path, size_t max_bytes, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return Error{path + ": cannot open the " + what + ": " + std::strerror(errno)};
  if (S_ISDIR(st.st_mode)) return Error{path + ": is a directory, not a " + what};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the " + what + ": " + std::strerror(errno)};
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {  // in chunks: a pipe or device has no size
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (text.size() > max_bytes)
      return Error{path + ": larger than the " + std::to_string(max_bytes >> 20) + " MiB a " + what +
                   " may have"};
  }
  if (in.bad()) return Error{path + ": read error: " + std::strerror(errno)};
  return text;
}

std::optional<double> parse_decimal(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  size_t i = 0, digits = 0;
  auto is_digit = [&](size_t k) { return k < s.size() && s[k] >= '0' && s[k] <= '9'; };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  while (is_digit(i)) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (is_digit(i)) ++i, ++digits;
  }
  if (digits == 0) return std::nullopt;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (!is_digit(i)) return std::nullopt;
    while (is_digit(i)) ++i;
  }
  if (i != s.size()) return std::nullopt;
  const std::string text(s);
  const double v = std::strtod(text.c_str(), nullptr);  // ERANGE on underflow is fine: v is the nearest
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

namespace {

// The UTF-8 character at text[at]: its length in bytes (1..4) and code point, or 0 where the bytes are not
// one (a stray continuation byte, a cut sequence, an overlong form, a surrogate, beyond U+10FFFF).
size_t utf8_char(std::string_view text, size_t at, char32_t& code) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[at + k]); };
  const unsigned char lead = byte(0);
  size_t n = 0;
  if (lead < 0x80) return code = lead, 1;
  if (lead >= 0xC2 && lead <= 0xDF)
    n = 2, code = lead & 0x1Fu;
  else if (lead >= 0xE0 && lead <= 0xEF)
    n = 3, code = lead & 0x0Fu;
  else if (lead >= 0xF0 && lead <= 0xF4)
    n = 4, code = lead & 0x07u;
  else
    return 0;
  if (at + n > text.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((byte(k) & 0xC0) != 0x80) return 0;
    code = code << 6 | (byte(k) & 0x3Fu);
  }
  const bool overlong = (n == 3 && code < 0x800) || (n == 4 && code < 0x10000);
  if (overlong || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return n;
}

// A control character (C0, DEL, C1) or a line or paragraph separator: what breaks or hides a line.
bool breaks_a_line(char32_t code) {
  return code < 0x20 || (code >= 0x7F && code <= 0x9F) || code == 0x2028 || code == 0x2029;
}

}  // namespace

std::string one_line(std::string_view text, size_t max_bytes) {
  std::string out;
  for (size_t at = 0; at < text.size() && out.size() <= max_bytes;) {
    char32_t code = 0;
    const size_t n = utf8_char(text, at, code);
    if (n > 0 && !breaks_a_line(code)) {
      out.append(text.substr(at, n));
      at += n;
      continue;
    }
    char escaped[12];
    if (n == 0)  // not UTF-8: the byte, so that the message stays valid UTF-8 (a JSON text may carry it)
      std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(text[at]));
    else if (code == '\n' || code == '\r' || code == '\t')
      std::snprintf(escaped, sizeof escaped, "\\%c", code == '\n' ? 'n' : code == '\r' ? 'r' : 't');
    else if (code < 0x80)
      std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned>(code));
    else
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(code));
    out += escaped;
    at += n == 0 ? 1 : n;
  }
  if (out.size() <= max_bytes) return out;
  size_t cut = max_bytes;
  while (cut > 0 && (static_cast<unsigned char>(out[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
  out.resize(cut);
  return out + "…";
}

bool one_line_text(std::string_view text) {
  for (size_t at = 0; at < text.size();) {
    char32_t code = 0;
    const size_t n = utf8_char(text, at, code);
    if (n == 0 || breaks_a_line(code)) return false;
    at += n;
  }
  return true;
}

std::string quoted_value(std::string_view text) {
  std::string out = "\"";  // (not "\"" + …: GCC 12 warns falsely of an overlapping memcpy there)
  out += one_line(text, 80);
  out += '"';
  return out;
}

bool plain_file_name(std::string_view name) {
  if (name.empty() || name.size() > 128 || name[0] == '.') return false;
  for (const char ch : name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.')) return false;
  return true;
}

}  // namespace rds
