#pragma once
// Skip/require policy of the vcan tests (the ros2_socketcan pattern): without a kernel vcan the tests
// skip with a message, unless CI=true or WBL_REQUIRE_VCAN=1, where they fail. The interface comes from
// WBL_CAN_IFACE (default vcan0; tools/can/uml_run.sh sets it inside user-mode Linux).
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "wbl/hal/socketcan/can_socket.hpp"

namespace wbl::test {

inline bool vcan_required() {
  const char* ci = std::getenv("CI");
  const char* req = std::getenv("WBL_REQUIRE_VCAN");
  return (ci != nullptr && std::strcmp(ci, "true") == 0) || (req != nullptr && std::strcmp(req, "1") == 0);
}

inline std::string can_iface() {
  const char* i = std::getenv("WBL_CAN_IFACE");
  return i != nullptr && *i != '\0' ? i : "vcan0";
}

/// Opens `s` on `iface` (with `cfg`), or skips/fails the test. Use as: WBL_OPEN_OR_SKIP(sock, cfg);
#define WBL_OPEN_OR_SKIP(sock, cfg)                                                                                  \
  do {                                                                                                               \
    if ((sock).open(cfg) != ::wbl::Status::kOk) {                                                                    \
      const std::string msg = std::string("no kernel CAN interface '") + (cfg).iface.data() + "' (errno " +         \
                              std::to_string((sock).last_errno()) +                                                  \
                              "): run under tools/can/uml_run.sh or create a vcan (ip link add dev vcan0 type vcan)"; \
      if (::wbl::test::vcan_required()) FAIL() << msg << " [required: CI=true or WBL_REQUIRE_VCAN=1]";               \
      GTEST_SKIP() << msg;                                                                                           \
    }                                                                                                                \
  } while (0)

inline hal::socketcan::CanSocketConfig socket_config(const std::string& iface) {
  hal::socketcan::CanSocketConfig c{};
  c.set_iface(iface.c_str());
  return c;
}

}  // namespace wbl::test
