#pragma once
// The QEMU board and firmware a ctest entry names (IMBRT_HIL_MACHINE,
// IMBRT_HIL_FIRMWARE), for the tests that start the emulated target.
#include <cstdlib>
#include <string>

#include "targets/hil/qemu_link.hpp"

namespace hil_test {

inline std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

inline imb::hil::QemuOptions qemu_options() {
  imb::hil::QemuOptions q;
  q.machine = env("IMBRT_HIL_MACHINE");
  q.firmware = env("IMBRT_HIL_FIRMWARE");
  q.cpu = imb::hil::cpu_for_machine(q.machine);
  return q;
}

}  // namespace hil_test
