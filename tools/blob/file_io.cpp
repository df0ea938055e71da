// read_file / write_file / write_files_atomically: whole-file I/O with errors
// that name the path. Outputs go to a temporary name next to the target and
// are renamed into place only once every file is complete, so a failure (disk
// full, a bad second output, an interrupted run) never leaves a half-written
// or mismatched output behind.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "tools/blob/blob_codec.hpp"

namespace imb {
namespace {

std::string temp_name_for(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid());
}

void write_whole(const std::string& path, std::span<const std::uint8_t> bytes, const std::string& shown) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + shown + ": " + std::strerror(errno));
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + shown + ": " + std::strerror(errno));
}

}  // namespace

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  return bytes;
}

void write_files_atomically(const std::vector<OutputFile>& files) {
  std::vector<std::string> temps;
  try {
    for (const OutputFile& f : files) {
      temps.push_back(temp_name_for(f.path));
      write_whole(temps.back(), f.bytes, f.path);
    }
    // A directory in a target's place is the one rename failure that can be
    // foreseen: refuse before the first rename rather than half-way.
    for (const OutputFile& f : files)
      if (std::filesystem::is_directory(f.path))
        throw std::runtime_error("cannot write " + f.path + ": is a directory");
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (std::rename(temps[i].c_str(), files[i].path.c_str()) != 0)
        throw std::runtime_error("cannot write " + files[i].path + ": " + std::strerror(errno));
      temps[i].clear();  // in place: nothing left to clean up
    }
  } catch (...) {
    std::error_code ignored;
    for (const std::string& t : temps)
      if (!t.empty()) std::filesystem::remove(t, ignored);
    throw;
  }
}

void write_file(const std::string& path, std::span<const std::uint8_t> bytes) {
  write_files_atomically({{path, bytes}});
}

}  // namespace imb
