#include "wbl/campaign/scenario_text.hpp"

#include <cmath>
#include <cstdio>

namespace wbl::campaign {
namespace {

std::string fixed3(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3f", rounded(v));
  return buf;
}

std::string point(const Vec3& p) { return fixed3(p[0]) + " " + fixed3(p[1]) + " " + fixed3(p[2]); }

}  // namespace

double rounded(double v) noexcept {
  const double r = std::round(v * 1000.0) / 1000.0;
  return r == 0.0 ? 0.0 : r;  // no "-0.000" in the text
}

Vec3 rounded(const Vec3& v) noexcept { return Vec3(rounded(v[0]), rounded(v[1]), rounded(v[2])); }

std::string scenario_text(const ScenarioSpec& spec) {
  std::string t;
  for (const auto& c : spec.comments) t += "# " + c + "\n";
  t += "name          = " + spec.name + "\n";
  if (!spec.description.empty()) t += "description   = " + spec.description + "\n";
  t += "duration      = " + fixed3(spec.duration) + "\n";
  t += "object_start  = " + point(spec.object_start) + "\n";
  if (spec.has_place) t += "place         = " + point(spec.place) + "\n";
  t += "base_start    = 0 0 0\n";
  if (!spec.grasp) t += "grasp         = off\n";
  for (const auto& m : spec.moves) t += "move          = " + fixed3(m.t) + "  " + point(m.position) + "\n";
  return t;
}

}  // namespace wbl::campaign
