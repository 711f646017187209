#pragma once
/// \file
/// The names by which files and the command line spell an enum's values: a constexpr table of
/// {value, name} pairs, looked up both ways. Every choice rameno prints or parses ("lm",
/// "optimality", "huber", "recommended", …) goes through one of these tables.

#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

namespace rameno {

template <class E>
using NameTable = std::pair<E, std::string_view>;

/// The name of `e` in `table`; "?" for a value the table lacks.
template <class E, std::size_t N>
[[nodiscard]] constexpr std::string_view name_in(const NameTable<E> (&table)[N], E e) {
  for (const auto& [v, n] : table)
    if (v == e) return n;
  return "?";
}

/// The value named `name` in `table`; nullopt for any other name.
template <class E, std::size_t N>
[[nodiscard]] constexpr std::optional<E> value_named(const NameTable<E> (&table)[N], std::string_view name) {
  for (const auto& [v, n] : table)
    if (n == name) return v;
  return std::nullopt;
}

}  // namespace rameno
