// Enum values by name and names by value, for the small tables behind the parse*/…Name()
// functions of the renderers' public enums (shading modes, depth modes).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

namespace softgpu {

template <class E, std::size_t N> using NameTable = std::array<std::pair<std::string_view, E>, N>;

template <class E, std::size_t N> std::optional<E> valueNamed(const NameTable<E, N>& table, std::string_view name) {
  for (const auto& [n, value] : table)
    if (n == name) return value;
  return std::nullopt;
}

/// The value's name, "unknown" for a value not in the table.
template <class E, std::size_t N> std::string_view nameOf(const NameTable<E, N>& table, E value) {
  for (const auto& [n, v] : table)
    if (v == value) return n;
  return "unknown";
}

}  // namespace softgpu
