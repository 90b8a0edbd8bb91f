// Prints the DBC description of the gateway protocol table (firmware/include/wbl/protocol/catalog.hpp).
// tools/can/wbl_gateway.dbc is this program's output; tests/can checks the two agree signal by signal.
// Usage: wbl_dbc_gen > tools/can/wbl_gateway.dbc
#include <cstdio>
#include <exception>
#include <cstdio>

#include "wbl/protocol/catalog.hpp"

namespace p = wbl::protocol;

static int run() {
  std::printf("VERSION \"wbl-gateway-1\"\n\n");
  std::printf("NS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\n");
  std::printf("BS_:\n\n");
  std::printf("BU_: CTRL GW\n\n");
  for (const p::MessageSpec& m : p::kMessages) {
    const char* tx = m.sender == p::Node::kController ? "CTRL" : "GW";
    const char* rx = m.sender == p::Node::kController ? "GW" : "CTRL";
    std::printf("BO_ %u %s: %u %s\n", m.id, m.name, m.length, tx);
    for (int i = 0; i < m.signal_count; ++i) {
      const p::SignalSpec& s = m.signals[i];
      std::printf(" SG_ %s : %u|%u@1%c (%.10g,%.10g) [%.10g|%.10g] \"%s\" %s\n", s.name, s.start_bit, s.length,
                  s.is_signed ? '-' : '+', s.factor, s.offset, s.min, s.max, s.unit, rx);
    }
    std::printf("\n");
  }
  std::printf("CM_ \"wbl base/arm gateway protocol. One CAN FD bus: 1 Mbit/s arbitration, 5 Mbit/s data (BRS). "
              "Little-endian signals. CHECKSUM: CRC-8/SAE-J1850 (classic) or CRC-16/CCITT-FALSE (FD) over the CAN ID "
              "(2 bytes LE) and every payload byte except the checksum. See tools/can/PROTOCOL.md.\";\n");
  for (const p::MessageSpec& m : p::kMessages) std::printf("CM_ BO_ %u \"%s\";\n", m.id, m.comment);
  std::printf("BA_DEF_  \"BusType\" STRING ;\n");
  std::printf("BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n");
  std::printf("BA_DEF_ BO_ \"GenMsgSendType\" ENUM \"Cyclic\",\"Event\";\n");
  std::printf("BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"ExtendedCAN\",\"reserved\",\"reserved\","
              "\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\","
              "\"reserved\",\"reserved\",\"reserved\",\"StandardCAN_FD\",\"ExtendedCAN_FD\";\n");
  std::printf("BA_DEF_ BO_ \"CANFD_BRS\" ENUM \"0\",\"1\";\n");
  std::printf("BA_DEF_DEF_  \"BusType\" \"CAN FD\";\n");
  std::printf("BA_DEF_DEF_  \"GenMsgCycleTime\" 0;\n");
  std::printf("BA_DEF_DEF_  \"GenMsgSendType\" \"Cyclic\";\n");
  std::printf("BA_DEF_DEF_  \"VFrameFormat\" \"StandardCAN\";\n");
  std::printf("BA_DEF_DEF_  \"CANFD_BRS\" \"1\";\n");
  std::printf("BA_ \"BusType\" \"CAN FD\";\n");
  for (const p::MessageSpec& m : p::kMessages) {
    if (m.period_us != 0) {
      std::printf("BA_ \"GenMsgCycleTime\" BO_ %u %u;\n", m.id, m.period_us / 1000);
    } else {
      std::printf("BA_ \"GenMsgSendType\" BO_ %u 1;\n", m.id);
    }
    std::printf("BA_ \"VFrameFormat\" BO_ %u %d;\n", m.id, m.fd ? 14 : 0);
    if (m.fd) std::printf("BA_ \"CANFD_BRS\" BO_ %u 1;\n", m.id);
  }
  std::printf("VAL_ %u REASON 0 \"Unspecified\" 1 \"LinkFault\" 2 \"Operator\" 3 \"Shutdown\" ;\n", p::msg_id::kStop);
  std::printf("VAL_ %u STATE 0 \"Init\" 1 \"Running\" 2 \"Faulted\" ;\n", p::msg_id::kCtrlHeartbeat);
  std::printf("VAL_ %u STATE 0 \"Init\" 1 \"Running\" 2 \"Faulted\" ;\n", p::msg_id::kGwHeartbeat);
  return 0;
}

/// An exception that reaches here is reported and ends the program with exit status 3, never an abort.
int main() {
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbl_dbc_gen: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "wbl_dbc_gen: internal error (unknown exception)\n");
  }
  return 3;
}
