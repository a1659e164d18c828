#include "sim/rcs/messages.hpp"

#include <cstdio>

namespace rds {

const char* severity_name(Severity s) {
  switch (s) {
    case Severity::Info:
      return "info";
    case Severity::Warning:
      return "warning";
    case Severity::Error:
      return "error";
  }
  return "?";
}

std::string format_text(const char* fmt, double a, double b, double c) {
  char text[240];
  std::snprintf(text, sizeof text, fmt, a, b, c);
  return text;
}

}  // namespace rds
