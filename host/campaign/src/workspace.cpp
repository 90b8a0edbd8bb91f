#include "wbl/campaign/workspace.hpp"

#include <algorithm>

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
  return kinematics::MountConfig{}.z + world::kShoulderHeight + world::kWristReachBound - world::kHandLength;
}

bool over_box(const world::Obstacle& box, double x, double y, double margin) noexcept {
  return x >= box.x_min - margin && x <= box.x_max + margin && y >= box.y_min - margin && y <= box.y_max + margin;
}

}  // namespace wbl::campaign
