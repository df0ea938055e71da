#include "tools/campaign/staged_files.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace imb::campaign {

namespace fs = std::filesystem;

StagedFiles::~StagedFiles() {
  std::error_code ignored;
  for (const std::string& n : names_) fs::remove(dir_ / temporary_name(n), ignored);
}

void StagedFiles::write(const std::string& name, const std::string& content) {
  const fs::path tmp = dir_ / temporary_name(name);
  names_.push_back(name);
  std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
  f << content;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + tmp.string());
}

void StagedFiles::adopt(const std::string& name) { names_.push_back(name); }

void StagedFiles::commit() {
  for (const std::string& n : names_)
    if (!fs::is_regular_file(dir_ / temporary_name(n)))
      throw std::runtime_error("output missing: " + (dir_ / temporary_name(n)).string());
  for (const std::string& n : names_) {
    std::error_code ec;
    fs::rename(dir_ / temporary_name(n), dir_ / n, ec);
    if (ec) throw std::runtime_error("cannot rename into " + (dir_ / n).string() + ": " + ec.message());
  }
  names_.clear();
}

void check_folder_writable(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + dir.string() + ": " + ec.message());
  StagedFiles probe(dir);
  probe.write(".write-probe", "probe\n");
  probe.commit();
  fs::remove(dir / ".write-probe", ec);
  if (ec) throw std::runtime_error("cannot remove the probe file in " + dir.string() + ": " + ec.message());
}

}  // namespace imb::campaign
