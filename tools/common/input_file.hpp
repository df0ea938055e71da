#pragma once
// The one input policy of the host tools (docs/cli.md, "Input policy"): every
// file a command reads — blobs, TOML configs, scenarios and runtime
// overrides, CSV inputs, the run-folder files `report` and `sweep` read —
// comes through read_input_file, which
//   - opens with O_NONBLOCK, so a FIFO cannot block the command forever,
//   - refuses anything but a regular file (directory, FIFO, device, socket),
//   - refuses a file larger than its kind's limit from fstat, before reading
//     a byte (a 1 GB sparse file costs nothing),
//   - reads the whole file with checked reads,
//   - records the file as an input, so no output of the command replaces it.
// Every refusal is a cli::FileError "PATH: …" or "cannot open|read PATH: …".
// Header-only: the fault-scenario reader (targets/fault_host) uses it too.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/blob/format.hpp"
#include "core/signature/manifest.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/input_registry.hpp"

namespace imb {

// What a file is called in a refusal and the most bytes it may hold.
struct InputKind {
  const char* name;
  std::uint64_t max_bytes;
  // A command's input, which none of its outputs may replace (input_registry.hpp);
  // false for a file the command itself keeps up to date (a sweep's manifest)
  // or just produced (a rendered PNG it checks).
  bool protected_from_outputs = true;
};

namespace input_kind {
// The largest blob the format allows (core/blob/format.hpp): nothing larger can be valid.
inline constexpr InputKind kBlob{"blob", imbrt::blob::kMaxBlobBytes};
// A blob, or a blob and its signed manifest (core/signature/manifest.hpp).
inline constexpr InputKind kImage{"blob or signed blob", imbrt::blob::kMaxBlobBytes + imbrt::signature::kManifestBytes};
// A key file of `imb key new`: two short lines.
inline constexpr InputKind kKeyFile{"key file", 4096};
// Train configs, runtime overrides, fault scenarios: a few kB in practice.
inline constexpr InputKind kToml{"TOML file", std::uint64_t{1} << 20};
// `infer`/`quantize` inputs and a run's episodes.csv (~100 bytes per episode).
inline constexpr InputKind kCsv{"CSV file", std::uint64_t{64} << 20};
// summary.json and a sweep's manifest (one small entry per run).
inline constexpr InputKind kJson{"JSON file", std::uint64_t{16} << 20};
// One-line markers (a sweep attempt's ATTEMPT and FAILED files).
inline constexpr InputKind kText{"text file", std::uint64_t{64} << 10};
// An ONNX model `imb blob import` reads: the MLPs a blob holds are kilobytes,
// so a model larger than the largest blob cannot be one of them.
inline constexpr InputKind kOnnx{"model (ONNX)", imbrt::blob::kMaxBlobBytes};
// A sweep's manifest, read and rewritten by the same sweep.
inline constexpr InputKind kSweepManifest{"JSON file", std::uint64_t{16} << 20, false};
// A PNG a renderer wrote for this command, checked before it is committed.
inline constexpr InputKind kRenderedPng{"PNG file", std::uint64_t{256} << 20, false};
}  // namespace input_kind

namespace input_file_detail {

inline const char* file_type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

// "16 MiB" for whole binary units, else the exact byte count.
inline std::string size_text(std::uint64_t bytes) {
  if (bytes >= (1u << 20) && bytes % (1u << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= (1u << 10) && bytes % (1u << 10) == 0) return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

// Closes the descriptor on every path out of read_input_file.
struct FdCloser {
  int fd;
  ~FdCloser() { ::close(fd); }
};

}  // namespace input_file_detail

// The whole of `path` under the policy above, or nullopt when it does not
// exist (ENOENT: an optional file); every other refusal throws cli::FileError.
inline std::optional<std::string> read_input_file_if_present(const std::string& path, const InputKind& kind) {
  namespace d = input_file_detail;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0 && errno == ENOENT) return std::nullopt;
  if (fd < 0) throw cli::FileError(path, "cannot open " + path + ": " + std::strerror(errno));
  const d::FdCloser closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw cli::FileError(path, "cannot read " + path + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw cli::FileError(path, path + ": not a regular file (" + d::file_type_name(st.st_mode) + ")");
  if (kind.protected_from_outputs) inputs::record(st.st_dev, st.st_ino, path);  // output policy
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > kind.max_bytes)
    throw cli::FileError(path, path + ": " + std::to_string(size) + " bytes, larger than a " + kind.name +
                                   " may be (" + d::size_text(kind.max_bytes) + ")");
  // Read until end of file, not just st_size bytes: a file that grew since
  // fstat is read up to the limit and refused past it, never cut short.
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::size_t got = 0;
  for (;;) {
    if (got == bytes.size()) {
      if (got > kind.max_bytes)
        throw cli::FileError(path, path + ": grew while being read, larger than a " + kind.name + " may be (" +
                                       d::size_text(kind.max_bytes) + ")");
      bytes.resize(static_cast<std::size_t>(std::min<std::uint64_t>(kind.max_bytes + 1, got + (64u << 10))));
    }
    const ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw cli::FileError(path, "cannot read " + path + ": " + std::strerror(errno));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  bytes.resize(got);  // shrank while being read: what is there now
  return bytes;
}

// The whole of `path` under the policy above; throws cli::FileError.
inline std::string read_input_file(const std::string& path, const InputKind& kind) {
  std::optional<std::string> bytes = read_input_file_if_present(path, kind);
  if (!bytes) throw cli::FileError(path, "cannot open " + path + ": " + std::strerror(ENOENT));
  return std::move(*bytes);
}

// The same, as bytes (blobs).
inline std::vector<std::uint8_t> read_input_bytes(const std::string& path, const InputKind& kind) {
  const std::string text = read_input_file(path, kind);
  return std::vector<std::uint8_t>(text.begin(), text.end());
}

}  // namespace imb
