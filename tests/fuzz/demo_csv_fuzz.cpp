// libFuzzer harness of the demonstration CSV reader (tools/demos parse_demo_csv) and of the learner's first steps on
// what it accepts (human -> robot mapping, event detection). Oracle:
//   refused  -> the message names the file and a line ("fuzz.csv:<n>: ...");
//   accepted -> at least demo_limits::kMinSamples samples, times strictly increasing from 0 within the model's span,
//               every value finite and inside the workspace; mapping and event detection then run without a crash
//               (they may refuse with std::invalid_argument, nothing else).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "wbl/demos/demo.hpp"
#include "wbl/demos/scene.hpp"
#include "wbl/learning/mapping.hpp"
#include "wbl/model/plausibility.hpp"

namespace {
[[noreturn]] void violated(const char* why, const std::string& detail = "") {
  std::fprintf(stderr, "demo CSV oracle violated: %s %s\n", why, detail.c_str());
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace pl = wbl::model::plausible;
  const std::string text(reinterpret_cast<const char*>(data), size);
  wbl::demos::Demo d;
  std::string err;
  if (!wbl::demos::parse_demo_csv(text, "fuzz.csv", d, &err)) {
    if (err.rfind("fuzz.csv:", 0) != 0) violated("message does not name the file:", err);
    const std::size_t at = std::string("fuzz.csv:").size();
    if (at >= err.size() || err[at] < '1' || err[at] > '9') violated("message does not name a line:", err);
    return 0;
  }
  if (d.samples.size() < wbl::demos::demo_limits::kMinSamples) violated("accepted too few samples");
  if (d.samples.front().t != 0.0) violated("accepted a start time other than 0");
  for (std::size_t i = 0; i < d.samples.size(); ++i) {
    const auto& s = d.samples[i];
    if (i > 0 && !(s.t > d.samples[i - 1].t)) violated("accepted non-increasing times");
    if (!(s.t <= pl::kMaxTimeSpan)) violated("accepted a time past the span");
    if (!pl::ee_in_workspace(s.wrist_position(0), s.wrist_position(1), s.wrist_position(2))) {
      violated("accepted a wrist outside the workspace");
    }
    if (!pl::in_workspace_xy(s.pelvis_x, s.pelvis_y) || !pl::yaw_plausible(s.pelvis_yaw)) {
      violated("accepted a pelvis outside the workspace");
    }
    if (!std::isfinite(s.wrist_velocity.norm())) violated("accepted a non-finite velocity");
  }
  const wbl::demos::Scene scene;
  try {
    const auto robot = wbl::learning::map_to_robot(d, scene.arm_mount_x);
    const auto e = wbl::learning::detect_events(robot, scene.pick_a, scene.place_b);
    if (e.pick_index < 0 || e.place_index < 0 || static_cast<std::size_t>(e.place_index) >= robot.samples.size()) {
      violated("event index out of range");
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
