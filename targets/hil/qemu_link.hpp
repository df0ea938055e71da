#pragma once
// An emulated MCU on the end of a byte link: starts qemu-system-arm with the
// firmware, its UART0 on a Unix socket this process listens on, and offers
// the socket as a hal::ByteLink. Started with posix_spawn and an argv array,
// never through a shell; stopped (SIGTERM, then waited for) on destruction.
#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "hal/byte_link.hpp"

namespace imb::hil {

struct QemuOptions {
  std::string qemu = "qemu-system-arm";  // looked up on PATH
  std::string machine = "mps2-an386";
  std::string cpu = "cortex-m4";
  std::filesystem::path firmware;
  int icount_shift = 10;  // -icount shift=N (instructions at 2^N ns); negative: no -icount
  int connect_timeout_ms = 10000;
};

// The QEMU machines the firmware is built for, and their CPUs.
std::string cpu_for_machine(const std::string& machine);  // throws std::invalid_argument if unknown

class QemuLink {
 public:
  // Throws std::runtime_error naming what failed (socket, spawn, no connection).
  explicit QemuLink(const QemuOptions& options);
  ~QemuLink();
  QemuLink(const QemuLink&) = delete;
  QemuLink& operator=(const QemuLink&) = delete;

  bool read(std::byte& out);                   // non-blocking, from what has arrived
  bool write(std::span<const std::byte> bytes);  // blocking; false if QEMU went away
  // Waits up to `timeout_ms` for more bytes; false on timeout or end of stream.
  bool wait_readable(int timeout_ms);
  // The QEMU command line, for messages and reports.
  const std::vector<std::string>& argv() const { return argv_; }
  // QEMU's exit status if it has ended (128 + signal), else -1.
  int exit_status();

 private:
  void start(const QemuOptions& options);
  void stop();  // closes the sockets, ends QEMU, removes the folder
  bool fill(int recv_flags);  // replaces the drained input buffer; false on nothing or the end
  std::vector<std::string> argv_;
  std::filesystem::path dir_;
  int listen_fd_ = -1;
  int fd_ = -1;
  pid_t pid_ = -1;
  int status_ = -1;
  std::vector<std::byte> in_;
  std::size_t in_at_ = 0;
  bool closed_ = false;  // the stream has ended
};

static_assert(imbrt::hal::ByteLink<QemuLink>);

}  // namespace imb::hil
