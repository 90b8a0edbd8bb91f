#pragma once
/// @file replay_assets.hpp
/// The replay page's script and style (replay.js, replay.css in this folder), embedded at build time by
/// sim/run/CMakeLists.txt (replay_assets.cpp.in).

namespace wbl::sim::run {

[[nodiscard]] const char* replay_js() noexcept;
[[nodiscard]] const char* replay_css() noexcept;

}  // namespace wbl::sim::run
