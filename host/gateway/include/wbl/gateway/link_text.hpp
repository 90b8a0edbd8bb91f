#pragma once
/// @file link_text.hpp
/// Human-readable link diagnostics for the end-of-run messages of `wbl run --hal socketcan` and `wbl gateway`:
/// fault and latch flags by name next to their hex value, and a plausibility finding with its signal, value and bound.
#include <cstdint>
#include <string>

#include "wbl/protocol/catalog.hpp"
#include "wbl/protocol/plausibility.hpp"

namespace wbl::gateway {

/// "0x4200 (gateway latched, implausible state)"; "0x0000 (none)".
[[nodiscard]] std::string describe_link_faults(std::uint16_t faults);
/// "0x11 (stop frame, implausible command)"; "0x00 (none)".
[[nodiscard]] std::string describe_latch_reasons(std::uint8_t reasons);
/// "ARM_STATE Q1 = 3.9 rad beyond 2.9973 rad (joint position outside the limits)"; "" when `f` is no finding.
[[nodiscard]] std::string describe_finding(protocol::MessageKind kind, const protocol::PlausibilityFinding& f);

}  // namespace wbl::gateway
