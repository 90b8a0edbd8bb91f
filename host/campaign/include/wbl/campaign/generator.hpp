#pragma once
/// @file generator.hpp
/// The seeded scenario generator of `wbl campaign`: N cases from one seed, bit-identical on every platform
/// (prng.hpp). Case i's family is the selected one, or for `all` pick, reach, edge in turn (i mod 3); its numbers
/// come from its own stream (case_stream), so a campaign's first cases do not change when N grows.
#include <cstdint>
#include <vector>

#include "wbl/campaign/campaign_case.hpp"
#include "wbl/campaign/prng.hpp"
#include "wbl/campaign/scenario_text.hpp"
#include "wbl/campaign/workspace.hpp"

namespace wbl::campaign {

struct GeneratorOptions {
  std::uint64_t seed = 1;
  int count = 10;
  FamilySelection families = FamilySelection::kAll;
  TaskTiming timing{};
};

[[nodiscard]] std::vector<CampaignCase> generate_campaign(const GeneratorOptions& options);

/// The family generators. `rng` is the case's stream; `local` numbers the cases of the edge family, which cycles
/// its kinds by it. Each fills the case's kind, reachability, expectation and move tags, and the scenario `spec`
/// (all but the description; `spec.name` is given).
void make_pick_case(SplitMix64& rng, const TaskTiming& timing, CampaignCase& out, ScenarioSpec& spec);
void make_reach_case(SplitMix64& rng, const TaskTiming& timing, CampaignCase& out, ScenarioSpec& spec);
void make_edge_case(SplitMix64& rng, int local, const TaskTiming& timing, CampaignCase& out, ScenarioSpec& spec);

/// [s] duration of a pick-and-place run (pick and edge families): the learned span plus 1.66 s to settle.
[[nodiscard]] double pick_run_duration(const TaskTiming& timing) noexcept;

/// A point on the lab table's top, 5 cm inside its edges, `height_lo`-`height_hi` above the top [m].
[[nodiscard]] Vec3 table_top_point(SplitMix64& rng, double height_lo, double height_hi);

/// True if the scenario text parses and passes check_world against the built-in skill configuration (whose obstacle
/// map is world::paper_lab()); *error says why not. The same checks `wbl run` applies before it runs.
[[nodiscard]] bool scenario_accepted(const std::string& text, const std::string& file, std::string* error);

}  // namespace wbl::campaign
