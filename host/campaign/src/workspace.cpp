#include "wbl/campaign/workspace.hpp"

#include <algorithm>
#include <cmath>

#include "wbl/kinematics/whole_body.hpp"
#include "wbl/skill/goal_policy.hpp"
#include "wbl/world/arm_reach.hpp"

namespace wbl::campaign {

double auto_reach_lead(const Vec3& from, const Vec3& to) noexcept {
  return std::max(skill::kMinReachLead, (to - from).norm() / skill::kAutoReachSpeed);
}

world::Obstacle lab_table() noexcept {
  const world::ObstacleMap map = world::paper_lab();
  for (int i = 0; i < map.count; ++i) {
    const world::Obstacle& b = map.boxes[static_cast<std::size_t>(i)];
    if (b.kind == world::ObstacleKind::kTable) return b;
  }
  return world::Obstacle{};
}

double max_tcp_height() noexcept {
  // Highest link7 rise of the shell: the wrist centre as close to the shoulder's vertical axis as the shell lets
  // link7 come (horizontal_min less the wrist offset), at the shell's wrist distance.
  const world::ArmReach shell{};
  const double wrist_horizontal = shell.horizontal_min - world::kWristOffset;
  const double rise = std::sqrt(shell.wrist_max * shell.wrist_max - wrist_horizontal * wrist_horizontal);
  return kinematics::MountConfig{}.z + world::kShoulderHeight + rise - world::kHandLength;
}

bool over_box(const world::Obstacle& box, double x, double y, double margin) noexcept {
  return x >= box.x_min - margin && x <= box.x_max + margin && y >= box.y_min - margin && y <= box.y_max + margin;
}

}  // namespace wbl::campaign
