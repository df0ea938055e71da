// imb blob to-c FILE [--name NAME] [--out FILE.c]: embeds a validated blob
// as a const byte array (source + header) for firmware without a filesystem,
// in the current format version (an older blob is upgraded, same values).
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/c_array_writer.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/common/atomic_file.hpp"

namespace imb {

int run_to_c(const ToCOptions& opt) {
  // The command line's own mistakes first (exit 2), before the file is read.
  if (!opt.name.empty())
    if (const std::string why = c_array_name_problem(opt.name); !why.empty())
      throw cli::UsageError("--name '" + opt.name + "' " + why);
  std::filesystem::path header_path(opt.out_path);
  header_path.replace_extension(".h");
  if (!opt.out_path.empty() && header_path == std::filesystem::path(opt.out_path))
    throw cli::UsageError("--out must not end in .h (the header is written next to it)");
  check_requested_plant(opt.plant);
  const auto file_bytes = read_file(opt.file);
  HostBlob parsed;
  const imbrt::Status st = decode_blob(file_bytes, parsed);
  if (st != imbrt::Status::ok)
    throw std::runtime_error(opt.file + ": invalid blob (" + imbrt::to_string(st) +
                             "); refusing to embed it");
  blob_plant(parsed, opt.file, opt.plant);
  // The firmware reads the weights in place, which needs the current (v2)
  // layout: an older blob is upgraded here, its values unchanged.
  const auto bytes = upgrade_blob(file_bytes, opt.file);
  const std::string name = opt.name.empty() ? c_identifier_from_path(opt.file) : opt.name;
  const std::string origin = std::filesystem::path(opt.file).filename().string();

  if (opt.out_path.empty()) {  // stdout: the source with its declarations inline
    const CArraySources c = render_c_array(bytes, name, name + ".h", origin);
    std::fwrite(c.header.data(), 1, c.header.size(), stdout);
    const std::string_view src = c.source;
    const auto body = src.find('\n', src.find("#include")) + 1;  // drop the #include line
    std::fwrite(src.data() + body, 1, src.size() - body, stdout);
    return 0;
  }
  const CArraySources c = render_c_array(bytes, name, header_path.filename().string(), origin);
  // Both or neither: a source without its header (or an old header) would not build.
  StagedFiles out;
  out.write(opt.out_path, c.source);
  out.write(header_path, c.header);
  out.commit();
  std::printf("wrote %s and %s (%s, %zu bytes)\n", opt.out_path.c_str(),
              header_path.string().c_str(), name.c_str(), bytes.size());
  return 0;
}

}  // namespace imb
