#pragma once
/// @file model_writer.hpp
/// Serialises a ModelImage in the model file format v1 (wbl/model/model_format.hpp, MODEL_FORMAT.md), the inverse
/// of wbl::model::parse_model: parse_model(encode_model(m)) reproduces m bit for bit.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "wbl/model/model.hpp"

namespace wbl::learning {

/// Encodes `m` (counts must be within the build capacities; throws std::invalid_argument otherwise).
[[nodiscard]] std::vector<std::uint8_t> encode_model(const model::ModelImage& m);

/// Writes bytes to a file (wbl::io::write_file); false with `error` = "<path>: <why>" on failure.
[[nodiscard]] bool write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes, std::string* error);
/// Reads a whole regular file of at most max_bytes (wbl::io::read_file); false with `error` set on failure.
[[nodiscard]] bool read_bytes(const std::string& path, std::vector<std::uint8_t>& bytes, std::string* error,
                              std::size_t max_bytes = std::size_t{64} << 20);

/// Writes a C++ header defining `inline constexpr std::uint8_t <symbol>[] = {...};` and `<symbol>_size`, for builds
/// without a file system (parse it with parse_model(<symbol>, <symbol>_size, ...)).
[[nodiscard]] bool write_cpp_array(const std::string& path, const std::vector<std::uint8_t>& bytes,
                                   const std::string& symbol, std::string* error);

}  // namespace wbl::learning
