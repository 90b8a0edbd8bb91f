#pragma once
/// @file collision_rows.hpp
/// Collision rows for the HQP's highest priority level: velocity dampers (Faverjon & Tournassoud, ICRA 1987; the
/// same form as Haviland & Corke's NEO, RA-L 2021, and holistic mobile manipulation controller, RA-L 2022). For a
/// robot point at signed distance d from an obstacle (world/distance.hpp), normal n from the obstacle to the point
/// and point Jacobian J (frame W), the distance rate is d_dot = n' J dq, and the damper asks
///     d_dot >= -xi (d - d_s) / (d_i - d_s)     while d < d_i,
/// i.e. one inequality row  C dq <= b  with  C = -n' J  and  b = xi (d - d_s) / (d_i - d_s)  [m/s]. The allowed
/// approach speed falls linearly to 0 at the security distance d_s, so d stays above d_s in continuous time; at a
/// period dt the discrete step keeps it above d_s as long as xi dt < d_i - d_s (checked by configure() for dt = 1 ms).
/// Below d_s, b < 0 and the row pushes the body out.
///
/// Bodies: the base footprint against every obstacle (one row per approaching corner: the nearest vertex pairs of
/// the two rectangles, world::footprint_vertex_distances, so a face parallel to a table face gets a row for each
/// of its corners; one separating-axis row while overlapping), and five arm points (elbow = link4's origin, wrist
/// centre = link5's, link7's origin, flange, hand TCP) against every table (and wall, optionally) as points against
/// the obstacle's box (world::point_distance: the height above the top over the table, the distance to it beside).
/// dq = [dx, dy, dyaw (world-frame base rates), dq1..dq7].
///
/// Capacity: at most kHqpMaxInequalityRows rows, the most urgent first (smallest d - d_s); the rest are counted in
/// `dropped`. No allocation, bounded work (obstacles x (base pairs + points)).
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "wbl/config.hpp"
#include "wbl/kinematics/whole_body.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"
#include "wbl/world/obstacle_map.hpp"

namespace wbl::control {

/// One body's damper.
struct VelocityDamper {
  double influence = 0.45;  ///< [m] d_i: rows exist while d < d_i
  double security = 0.05;   ///< [m] d_s in [0, d_i): the distance the body does not cross
  double gain = 1.0;        ///< [m/s] xi > 0: approach speed allowed at d = d_i
};

/// Which robot part a row keeps clear.
enum class CollisionBody : std::uint8_t {
  kBase = 0,  ///< base footprint
  kElbow,     ///< link4's origin
  kWrist,     ///< link5's origin (wrist centre)
  kLink7,     ///< link7's origin
  kFlange,    ///< flange (link8)
  kHandTcp,   ///< Franka Hand TCP
};
inline constexpr int kCollisionPointCount = 5;  ///< arm points, CollisionBody::kElbow .. kHandTcp

struct CollisionRowsConfig {
  world::Footprint footprint{};
  kinematics::MountConfig mount{};
  VelocityDamper base{0.45, 0.05, 1.0};  ///< time constant (d_i - d_s) / xi = 0.4 s: 1 m/s brakes at 2.5 m/s^2
  /// Elbow, wrist centre, link7, flange, TCP. d_s includes the link's radius about the point (about 7 cm for the
  /// arm links; the flange sits in the hand's body); the TCP is the fingertip centre.
  std::array<VelocityDamper, kCollisionPointCount> points{
      {{0.25, 0.10, 0.5}, {0.25, 0.10, 0.5}, {0.20, 0.08, 0.5}, {0.15, 0.05, 0.5}, {0.12, 0.02, 0.5}}};
  int base_rows_per_obstacle = 2;  ///< nearest distinct vertex pairs per obstacle, in [1, 8]
  bool points_vs_walls = true;     ///< arm points also against walls (always against tables)
  bool arm_points = true;          ///< false: base rows only (the controller's box limits use no others)
};

/// kInvalidConfig unless footprint and mount validate, every damper has finite 0 <= d_s < d_i <= 5 m and
/// 0 < xi <= 10 m/s with xi * 1 ms < d_i - d_s, and base_rows_per_obstacle is in range.
[[nodiscard]] Status validate(const CollisionRowsConfig& config) noexcept;

/// What one row keeps apart.
struct CollisionRowInfo {
  CollisionBody body = CollisionBody::kBase;
  std::int8_t obstacle = -1;  ///< map index
  /// Base rows: the vertex pair (world::footprint_vertex_distances index 0-7), or 8 for the separating-axis row of
  /// an overlap. Arm rows: 0.
  std::int8_t feature = 0;
  double distance = 0.0;  ///< [m] d
};

/// Rows C dq <= d, the first `count` valid, most urgent first.
struct CollisionRows {
  using RowMatrix = Eigen::Matrix<double, kHqpMaxInequalityRows, kDof>;
  using RowVector = Eigen::Matrix<double, kHqpMaxInequalityRows, 1>;
  /// [-] on the linear rates, [m/rad] on the angular ones: C dq is a distance rate [m/s]
  RowMatrix c = RowMatrix::Zero();
  RowVector d = RowVector::Zero();  ///< [m/s]
  std::array<CollisionRowInfo, kHqpMaxInequalityRows> info{};
  int count = 0;
  int dropped = 0;  ///< rows within their influence distance that did not fit (the least urgent)
};

/// Builds the rows for one tick. Holds the configuration and a fixed candidate buffer.
class CollisionRowBuilder {
 public:
  /// kInvalidConfig (previous configuration kept) unless validate() passes.
  [[nodiscard]] Status configure(const CollisionRowsConfig& config) noexcept;
  [[nodiscard]] const CollisionRowsConfig& config() const noexcept { return config_; }

  /// @param base_pose [x m, y m, yaw rad] of B in W
  /// @param arm_frames_r link1..link7, flange, TCP in R (kinematics::arm_frames, or pose_jacobian's frames)
  /// kNotInitialized before configure(); kInvalidArgument (rows untouched) for a non-finite input or an invalid map.
  [[nodiscard]] Status build(const BaseVec& base_pose, const kinematics::ArmFrames& arm_frames_r,
                             const world::ObstacleMap& map, CollisionRows& rows) noexcept;
  /// Same from the whole-body joint vector q = [x, y, yaw, q1..q7] (evaluates the arm's FK).
  [[nodiscard]] Status build(const JointVec& q, const world::ObstacleMap& map, CollisionRows& rows) noexcept;

 private:
  struct Candidate {
    double key = 0.0;  ///< d - d_s [m]: smaller is more urgent
    double distance = 0.0;
    Vec3 direction = Vec3::Zero();  ///< base: d distance / d (x, y, yaw); arm: unit normal in W
    CollisionBody body = CollisionBody::kBase;
    std::int8_t obstacle = -1;
    std::int8_t feature = 0;
  };
  void offer(const Candidate& c) noexcept;

  CollisionRowsConfig config_{};
  bool configured_ = false;
  std::array<Candidate, kHqpMaxInequalityRows> kept_{};  ///< sorted by key
  int kept_count_ = 0;
  int dropped_ = 0;
};

}  // namespace wbl::control
