#include "targets/hil/qemu_link.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace imb::hil {
namespace {

std::runtime_error failure(const std::string& what) {
  return std::runtime_error("hil: " + what + (errno != 0 ? std::string(": ") + std::strerror(errno) : ""));
}

}  // namespace

std::string cpu_for_machine(const std::string& machine) {
  if (machine == "mps2-an386") return "cortex-m4";
  if (machine == "mps2-an385") return "cortex-m3";
  throw std::invalid_argument("hil: unknown machine '" + machine + "' (mps2-an386 or mps2-an385)");
}

void prepare_flash_file(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(path, ec)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec || !fs::is_regular_file(path) || size != kFlashImageBytes)
      throw std::runtime_error("hil: " + path.string() + ": not a flash image (a file of exactly " +
                               std::to_string(kFlashImageBytes) + " bytes)");
    return;
  }
  const fs::path tmp = path.string() + ".tmp";
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) throw failure("cannot create the flash image " + tmp.string());
    std::fclose(f);
  }
  fs::resize_file(tmp, kFlashImageBytes, ec);  // all zeros, sparse: blank slots
  if (!ec) fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp);
    throw std::runtime_error("hil: cannot create the flash image " + path.string() + ": " + ec.message());
  }
}

namespace {
// QEMU's option parser splits at commas; a doubled comma is a literal one.
std::string qemu_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) out += c == ',' ? std::string(",,") : std::string(1, c);
  return out;
}
}  // namespace

QemuLink::QemuLink(const QemuOptions& o) {
  try {
    start(o);
  } catch (...) {
    stop();  // a half-started QEMU must not outlive the failure
    throw;
  }
}

QemuLink::~QemuLink() { stop(); }

void QemuLink::start(const QemuOptions& o) {
  if (!std::filesystem::is_regular_file(o.firmware))
    throw std::runtime_error("hil: firmware not found: " + o.firmware.string());
  char tmpl[] = "/tmp/imb-hil-XXXXXX";  // fixed prefix: QEMU's option parser splits paths at commas
  if (mkdtemp(tmpl) == nullptr) throw failure("mkdtemp");
  dir_ = tmpl;
  const std::string sock = (dir_ / "uart0.sock").string();

  listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, sock.c_str(), sizeof addr.sun_path - 1);
  if (listen_fd_ < 0 || bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      listen(listen_fd_, 1) != 0)
    throw failure("listening on " + sock);

  argv_ = {o.qemu, "-M", o.machine, "-cpu", o.cpu, "-display", "none", "-monitor", "none",
           "-chardev", "socket,id=uart0,path=" + sock, "-serial", "chardev:uart0",
           "-semihosting-config", "enable=on,target=native"};
  if (!o.flash.empty()) {
    prepare_flash_file(o.flash);
    argv_.insert(argv_.end(), {"-object",
                               "memory-backend-file,id=imbflash,size=" + std::to_string(kFlashImageBytes) +
                                   ",mem-path=" + qemu_escaped(std::filesystem::absolute(o.flash).string()) +
                                   (o.flash_read_only ? ",share=off" : ",share=on"),
                               "-machine", "memory-backend=imbflash"});
  }
  if (o.icount_shift >= 0) {
    argv_.push_back("-icount");
    argv_.push_back("shift=" + std::to_string(o.icount_shift));
  }
  argv_.push_back("-kernel");
  argv_.push_back(o.firmware.string());

  std::vector<char*> args;
  for (const std::string& a : argv_) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  const int rc = posix_spawnp(&pid_, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    pid_ = -1;
    errno = rc;
    throw failure("cannot start " + o.qemu);
  }

  pollfd p{listen_fd_, POLLIN, 0};
  for (int waited = 0; fd_ < 0; waited += 100) {
    if (exit_status() >= 0)
      throw std::runtime_error("hil: " + o.qemu + " exited with status " + std::to_string(status_) +
                               " before connecting");
    if (waited >= o.connect_timeout_ms) throw std::runtime_error("hil: QEMU did not connect to " + sock);
    if (poll(&p, 1, 100) > 0) fd_ = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
  }
}

void QemuLink::stop() {
  if (fd_ >= 0) close(fd_);
  if (listen_fd_ >= 0) close(listen_fd_);
  fd_ = listen_fd_ = -1;
  if (pid_ > 0 && exit_status() < 0) {
    kill(pid_, SIGTERM);
    int st = 0;
    while (waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
    }
  }
  pid_ = -1;
  if (!dir_.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    dir_.clear();
  }
}

void QemuLink::kill_now() {
  if (pid_ > 0 && exit_status() < 0) {
    kill(pid_, SIGKILL);
    int st = 0;
    while (waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
    }
    status_ = 128 + SIGKILL;
  }
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  closed_ = true;
  in_.clear();
  in_at_ = 0;
}

int QemuLink::exit_status() {
  if (status_ >= 0 || pid_ <= 0) return status_;
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) == pid_) status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return status_;
}

bool QemuLink::fill(int flags) {
  std::byte buf[4096];
  ssize_t n;
  while ((n = recv(fd_, buf, sizeof buf, flags)) < 0 && errno == EINTR) {
  }
  if (n == 0) closed_ = true;  // QEMU has gone
  if (n <= 0) return false;
  in_.assign(buf, buf + n);
  in_at_ = 0;
  return true;
}

bool QemuLink::read(std::byte& out) {
  if (in_at_ == in_.size() && (closed_ || !fill(MSG_DONTWAIT))) return false;
  out = in_[in_at_++];
  return true;
}

bool QemuLink::write(std::span<const std::byte> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

bool QemuLink::wait_readable(int timeout_ms) {
  if (in_at_ < in_.size()) return true;
  if (closed_) return false;
  pollfd p{fd_, POLLIN, 0};
  int rc;
  while ((rc = poll(&p, 1, timeout_ms)) < 0 && errno == EINTR) {
  }
  return rc > 0 && fill(MSG_DONTWAIT);  // readable with nothing to read: the end of the stream
}

}  // namespace imb::hil
