#pragma once
/// @file init_text.hpp
/// The message for a skill that would not initialise (skill::InitError): a configuration error names the field,
/// its value and the allowed range and does not blame the model file; so does a controller configuration error
/// (the field of control::ControllerConfig and the check it failed); a later stage names the model it read.
#include <string>

#include "wbl/sim/scenario.hpp"
#include "wbl/skill/skill.hpp"

namespace wbl::sim::run {

/// "skill configuration: <problem>, field <key> = <value> (allowed [<min>, <max>])", prefixed "<file>:<line>: " when
/// the field is one of `scenario`'s overrides; "controller configuration: <status>, field <field> (<problem>)"; or
/// "<stage> (<model_path>): <status>".
[[nodiscard]] std::string describe(const skill::InitError& e, const std::string& model_path,
                                   const Scenario* scenario = nullptr);

}  // namespace wbl::sim::run
