#pragma once
/// @file campaign_case.hpp
/// One generated case: its scenario text (a `.scn` file anyone can rerun with `wbl run`), the parsed scenario, and
/// what the generator expects of it. A case is *reachable* when a robot could serve every target the person poses
/// (expected verdict: PASS, every check of the run report); otherwise it is *unreachable* and the expected outcome
/// is "refused up front": the scenario parser rejects the file, or the skill refuses each unreachable target when
/// it arrives, and nothing unsafe happens.
#include <cstdint>
#include <string>
#include <vector>

#include "wbl/sim/scenario.hpp"
#include "wbl/types.hpp"

namespace wbl::campaign {

enum class Family : std::uint8_t {
  kPick = 0,   ///< pick-and-place from A to B, the object moved 1-2 times on the table first
  kReach = 1,  ///< grasp off: 1-4 reach targets in free space left of, right of and behind the robot's path
  kEdge = 2,   ///< one named edge case each (EdgeKind)
};
[[nodiscard]] const char* to_string(Family f) noexcept;

/// The edge cases, in the order the edge family cycles through them.
enum class EdgeKind : std::uint8_t {
  kTwoMoves50ms = 0,    ///< two moves 50 ms apart (reachable)
  kMoveDuringGrasp,     ///< the object nudged 5-25 cm on the table around the learned grasp time (reachable)
  kMoveAfterPlace,      ///< moved after the learned place time: less than the skill's shortest reach lead left in the
                        ///< learned span (unreachable in time)
  kSameSpotTwice,       ///< two moves to the same point (reachable)
  kAboveReach,          ///< open floor, 1.45-1.60 m high: just above the Panda's reach with the hand down
  kThreeMetresHigh,     ///< 3 m above the open floor
  kBeyondWall,          ///< beyond the room's wall, 0.9-1.5 m out (no base pose inside the room reaches it)
  kInsideTable,         ///< inside the table below its top (the scenario parser rejects it)
};
inline constexpr int kEdgeKindCount = 8;
[[nodiscard]] const char* to_string(EdgeKind k) noexcept;

/// What a move was sampled as (reach family: the sector; others: "table" or the edge's point).
struct MoveTag {
  std::string where;       ///< "left", "right", "behind", "table", "floor", "beyond wall", "inside table"
  Vec3 position = Vec3::Zero();
  double t = 0.0;          ///< [s]
  bool reachable = true;   ///< a robot could serve it (position and time)
};

struct CampaignCase {
  int index = 0;                  ///< 0-based, over the whole campaign
  Family family = Family::kPick;
  EdgeKind edge = EdgeKind::kTwoMoves50ms;  ///< edge family only
  std::string kind;               ///< one line: what the case is ("2 moves", "left,behind", the edge kind)
  std::string file_name;          ///< "case_0007.scn"
  std::string text;               ///< the scenario file
  bool reachable = true;          ///< every move reachable (see the file comment)
  std::string expectation;        ///< why the generator expects what it expects
  std::vector<MoveTag> moves;     ///< one per scenario move, in file order
  bool parsed = false;            ///< parse_scenario accepted the text
  std::string parse_error;        ///< when !parsed
  sim::Scenario scenario{};       ///< when parsed
};

/// Which families a campaign draws from.
enum class FamilySelection : std::uint8_t { kAll, kPick, kReach, kEdge };
[[nodiscard]] const char* to_string(FamilySelection f) noexcept;
/// "all", "pick", "reach", "edge"; false for anything else.
[[nodiscard]] bool parse_family_selection(const std::string& word, FamilySelection& out) noexcept;

}  // namespace wbl::campaign
