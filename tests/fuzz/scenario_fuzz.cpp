// libFuzzer harness of the scenario parser (sim::parse_scenario(text, file)). Format-agnostic on purpose (the
// format evolves): the oracle is only the parser's documented contract, not its fields:
//   refused  -> a message that starts with the file name ("fuzz.scn:<line>: <field>: <what>");
//   accepted -> no message;
//   either   -> the same verdict and message when parsed again (no hidden state), and no crash, no sanitizer report,
//               no hang (-timeout) on any input.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "wbl/sim/scenario.hpp"

namespace {
[[noreturn]] void violated(const char* why, const std::string& detail = "") {
  std::fprintf(stderr, "scenario parser oracle violated: %s %s\n", why, detail.c_str());
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const wbl::sim::ScenarioResult a = wbl::sim::parse_scenario(text, "fuzz.scn");
  if (!a.ok && a.error.rfind("fuzz.scn", 0) != 0) violated("message does not name the file:", a.error);
  if (a.ok && !a.error.empty()) violated("accepted with a message:", a.error);
  const wbl::sim::ScenarioResult b = wbl::sim::parse_scenario(text, "fuzz.scn");
  if (a.ok != b.ok || a.error != b.error) violated("a second parse disagrees:", a.error + " | " + b.error);
  return 0;
}
