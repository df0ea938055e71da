#pragma once
// An emulated MCU on the end of a byte link: starts qemu-system-arm with the
// firmware, its UART0 on a Unix socket this process listens on, and offers
// the socket as a hal::ByteLink. Started with posix_spawn and an argv array,
// never through a shell; stopped (SIGTERM, then waited for) on destruction.
// With a flash file, the board's machine RAM (the 16 MiB PSRAM at 0x21000000
// that holds the deploy slots, targets/mps2/mps2.ld) is that file, mapped
// shared: each byte the firmware stores is in the file at once, so killing
// QEMU at any point is a power loss that keeps what was written.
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
  // Empty: the slots live in QEMU's own memory and end with it. Else the
  // machine RAM file (created blank, kFlashImageBytes, if missing).
  std::filesystem::path flash;
  bool flash_read_only = false;  // map it private: the firmware boots from it, its writes are not kept
};

// QEMU's mps2 machine RAM: a flash file is exactly this long (QEMU refuses any other size).
inline constexpr std::uintmax_t kFlashImageBytes = 16u << 20;

// Makes `path` a blank flash image if it does not exist (whole or not at all);
// throws std::runtime_error naming the file if it exists with another size.
void prepare_flash_file(const std::filesystem::path& path);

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
  // Power loss: SIGKILL, no chance to clean up; the link is closed.
  void kill_now();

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
