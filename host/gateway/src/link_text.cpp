#include "wbl/gateway/link_text.hpp"

#include <cmath>
#include <cstdio>

#include "wbl/protocol/gateway_node.hpp"
#include "wbl/protocol/link_monitor.hpp"

namespace wbl::gateway {

namespace p = protocol;

std::string describe_link_faults(std::uint16_t faults) {
  char names[512];
  (void)p::describe_link_faults(faults, names, sizeof names);
  char buf[600];
  std::snprintf(buf, sizeof buf, "0x%04x (%s)", faults, names);
  return buf;
}

std::string describe_latch_reasons(std::uint8_t reasons) {
  char names[256];
  (void)p::describe_latch_reasons(reasons, names, sizeof names);
  char buf[300];
  std::snprintf(buf, sizeof buf, "0x%02x (%s)", reasons, names);
  return buf;
}

std::string describe_finding(p::MessageKind kind, const p::PlausibilityFinding& f) {
  if (f.ok() || kind == p::MessageKind::kCount) return "";
  const int j = f.index + 1;
  char signal[16];
  const char* unit = "";
  switch (f.what) {
    case p::Implausible::kJointPosition:
    case p::Implausible::kJointStep:
      std::snprintf(signal, sizeof signal, "Q%d", j);
      unit = "rad";
      break;
    case p::Implausible::kJointVelocity:
      std::snprintf(signal, sizeof signal, "DQ%d", j);
      unit = "rad/s";
      break;
    case p::Implausible::kJointTorque:
      std::snprintf(signal, sizeof signal, "TAU%d", j);
      unit = "Nm";
      break;
    case p::Implausible::kBaseVelocity:
      std::snprintf(signal, sizeof signal, "|VX,VY|");
      unit = "m/s";
      break;
    case p::Implausible::kBaseYawRate:
      std::snprintf(signal, sizeof signal, "WZ");
      unit = "rad/s";
      break;
    case p::Implausible::kBasePositionStep:
      std::snprintf(signal, sizeof signal, "|dX,dY|");
      unit = "m";
      break;
    case p::Implausible::kBaseYawStep:
      std::snprintf(signal, sizeof signal, "dYAW");
      unit = "rad";
      break;
    case p::Implausible::kNone:
      return "";
  }
  const bool step = f.what == p::Implausible::kJointStep;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s %s%s = %.6g %s beyond %.6g %s (%s)", p::spec(kind).name, step ? "step " : "",
                signal, f.value, unit, std::copysign(f.limit, f.value), unit, p::to_string(f.what));
  return buf;
}

}  // namespace wbl::gateway
