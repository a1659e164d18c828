#include "sim/rcs/messages.hpp"

#include <cstdio>

namespace rds {

std::string format_text(const char* fmt, double a, double b, double c) {
  char text[240];
  std::snprintf(text, sizeof text, fmt, a, b, c);
  return text;
}

}  // namespace rds
