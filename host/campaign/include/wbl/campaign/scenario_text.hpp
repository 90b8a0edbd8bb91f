#pragma once
/// @file scenario_text.hpp
/// Writes a generated scenario in the shipped `.scn` format (host/data/scenarios/README.md): every number with
/// three decimals (millimetres, milliseconds), so the text is the case and parsing it gives back what was sampled
/// up to that rounding.
#include <string>
#include <vector>

#include "wbl/types.hpp"

namespace wbl::campaign {

struct TextMove {
  double t = 0.0;                ///< [s]
  Vec3 position = Vec3::Zero();  ///< [m] W
};

struct ScenarioSpec {
  std::string name;
  std::string description;
  std::vector<std::string> comments;  ///< header lines (without the leading "# ")
  double duration = 0.0;              ///< [s]
  Vec3 object_start = Vec3::Zero();
  bool has_place = false;
  Vec3 place = Vec3::Zero();          ///< no via time: the skill uses the learned place time
  bool grasp = true;                  ///< false writes the skill override `grasp = off`
  std::vector<TextMove> moves;        ///< no via time, no intent: the skill decides
};

/// [s] or [m] rounded as the text writes it (three decimals).
[[nodiscard]] double rounded(double v) noexcept;
[[nodiscard]] Vec3 rounded(const Vec3& v) noexcept;

[[nodiscard]] std::string scenario_text(const ScenarioSpec& spec);

}  // namespace wbl::campaign
