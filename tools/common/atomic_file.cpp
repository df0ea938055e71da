#include "tools/common/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace imb {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void cannot_write(const fs::path& target, const std::string& reason) {
  throw std::runtime_error("cannot write " + target.string() + ": " + reason);
}

// Writes `content` to `temp`; errors name `target`, the file the user asked for.
void write_whole(const fs::path& temp, std::string_view content, const fs::path& target) {
  std::FILE* f = std::fopen(temp.c_str(), "wb");
  if (f == nullptr) cannot_write(target, std::strerror(errno));
  const bool wrote = std::fwrite(content.data(), 1, content.size(), f) == content.size() && std::fflush(f) == 0;
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;  // a full disk may only show here
  if (!wrote || !closed) cannot_write(target, std::strerror(wrote ? errno : write_errno));
}

}  // namespace

fs::path StagedFiles::temporary_name(const fs::path& file) {
  return file.parent_path() / ("." + file.filename().string() + ".tmp-" + std::to_string(::getpid()));
}

StagedFiles::~StagedFiles() {
  std::error_code ignored;
  for (const fs::path& t : targets_) fs::remove(temporary_name(t), ignored);
}

void StagedFiles::write(const fs::path& file, std::string_view content) {
  adopt(file);  // registered first, so a failed write is cleaned up too
  write_whole(temporary_name(targets_.back()), content, targets_.back());
}

void StagedFiles::adopt(const fs::path& file) { targets_.push_back(dir_ / file); }

void StagedFiles::commit() {
  for (const fs::path& t : targets_) {
    if (!fs::is_regular_file(temporary_name(t)))
      throw std::runtime_error("output missing: " + temporary_name(t).string());
    // A folder in a target's place is the one rename failure that can be
    // foreseen: refuse before the first rename rather than half-way.
    if (fs::is_directory(t)) cannot_write(t, "is a directory");
  }
  while (!targets_.empty()) {
    const fs::path& t = targets_.front();
    if (std::rename(temporary_name(t).c_str(), t.c_str()) != 0) cannot_write(t, std::strerror(errno));
    targets_.erase(targets_.begin());  // in place: nothing left to clean up
  }
}

void write_file_atomically(const fs::path& file, std::string_view content) {
  StagedFiles staged;
  staged.write(file, content);
  staged.commit();
}

void check_folder_writable(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + dir.string() + ": " + ec.message());
  const fs::path probe = dir / ".write-probe";
  write_file_atomically(probe, "probe\n");
  fs::remove(probe, ec);
  if (ec) throw std::runtime_error("cannot remove the probe file in " + dir.string() + ": " + ec.message());
}

}  // namespace imb
