// Standalone gateway emulator (the same program as `wbl gateway`), built even when the `wbl` CLI is not.
#include <cstdio>
#include <exception>
#include "wbl/gateway/emulator.hpp"

/// An exception that reaches here is reported and ends the program with exit status 3, never an abort.
int main(int argc, char** argv) {
  try {
    return wbl::gateway::gateway_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbl_gateway: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "wbl_gateway: internal error (unknown exception)\n");
  }
  return 3;
}
