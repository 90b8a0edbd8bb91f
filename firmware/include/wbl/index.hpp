#pragma once
/// @file index.hpp
/// The one conversion from the project's int counts and loop indices (config.hpp's sizes are int, as Eigen's Index
/// is signed) to a std::array or buffer subscript. Integers and enumerators only; a negative index is a bug that the
/// caller's bounds checks exclude before the subscript. An enumerator that numbers a table's rows is an index too.
#include <cstddef>
#include <type_traits>

namespace wbl {

template <typename I>
[[nodiscard]] constexpr std::size_t to_index(I i) noexcept {
  static_assert(std::is_integral_v<I> || std::is_enum_v<I>, "to_index takes an integer or an enumerator");
  return static_cast<std::size_t>(i);
}

}  // namespace wbl
