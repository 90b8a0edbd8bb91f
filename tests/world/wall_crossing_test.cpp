// Lines on the floor against the room's walls: through a wall or not, along a wall's face, tables ignored.
#include <gtest/gtest.h>

#include "wbl/world/wall_crossing.hpp"

namespace {

using Eigen::Vector2d;
using wbl::world::crosses_a_wall;
using wbl::world::paper_lab;

TEST(WallCrossing, ALineThroughAWallCrossesItAndOneInsideTheRoomDoesNot) {
  const auto lab = paper_lab();  // walls' inner faces at x = -1.5, 5.5 and y = -2.5, 3.5
  EXPECT_TRUE(crosses_a_wall(Vector2d(0.0, 0.0), Vector2d(6.0, 0.0), lab));    // east wall
  EXPECT_TRUE(crosses_a_wall(Vector2d(0.0, 0.0), Vector2d(-2.0, -3.0), lab));  // through the south-west corner
  EXPECT_TRUE(crosses_a_wall(Vector2d(0.0, 3.6), Vector2d(0.0, 3.6), lab));    // a point inside a wall
  EXPECT_FALSE(crosses_a_wall(Vector2d(0.0, 0.0), Vector2d(5.4, 3.4), lab));
  EXPECT_FALSE(crosses_a_wall(Vector2d(0.0, 0.0), Vector2d(4.0, 0.5), lab));  // over the table: tables do not count
}

TEST(WallCrossing, TheResultDoesNotDependOnTheDirectionOfTheLine) {
  const auto lab = paper_lab();
  const Vector2d pts[] = {{0, 0}, {6, 0}, {-2, -3}, {5.4, 3.4}, {2, 3.55}, {-1.6, 1}};
  for (const auto& a : pts) {
    for (const auto& b : pts) EXPECT_EQ(crosses_a_wall(a, b, lab), crosses_a_wall(b, a, lab));
  }
}

}  // namespace
