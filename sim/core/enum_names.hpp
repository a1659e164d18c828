#pragma once
// One table per enum that has names (how it is spelt in files, on the wire, in messages and on the command
// line): to_string, parsing and the list of choices all read it, so a name is written once.
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace rds {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

template <class E, size_t N>
constexpr std::string_view name_in(const std::array<EnumName<E>, N>& table, E value) {
  for (const EnumName<E>& e : table)
    if (e.value == value) return e.name;
  return "?";
}

template <class E, size_t N>
constexpr std::optional<E> value_in(const std::array<EnumName<E>, N>& table, std::string_view name) {
  for (const EnumName<E>& e : table)
    if (e.name == name) return e.value;
  return std::nullopt;
}

// "\"ode\", \"reference\" or \"none\"": the choices, for an error message.
template <class E, size_t N>
std::string choices_in(const std::array<EnumName<E>, N>& table) {
  std::string s;
  for (size_t k = 0; k < N; ++k)
    s += (k == 0 ? "" : k + 1 == N ? " or " : ", ") + ("\"" + std::string(table[k].name) + "\"");
  return s;
}

}  // namespace rds
