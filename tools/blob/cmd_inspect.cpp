// imb blob inspect FILE [--json]: header, metadata, networks, per-layer
// weight statistics and CRC status. The report is built once as JSON and
// either dumped (--json) or rendered as text, so both always agree.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"

namespace imb {
namespace {

using nlohmann::json;

json stats(const std::vector<float>& v) {
  if (v.empty()) return json::object();
  double lo = v[0], hi = v[0], sum = 0.0, sq = 0.0;
  for (float x : v) {
    lo = std::min<double>(lo, x);
    hi = std::max<double>(hi, x);
    sum += x;
  }
  const double mean = sum / static_cast<double>(v.size());
  for (float x : v) sq += (x - mean) * (x - mean);
  return {{"min", lo}, {"max", hi}, {"mean", mean}, {"std", std::sqrt(sq / static_cast<double>(v.size()))}};
}

std::uint32_t le32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return imbrt::le::u32(std::as_bytes(std::span(b)), at);
}

std::uint16_t version_of(const std::vector<std::uint8_t>& b) {
  return imbrt::le::u16(std::as_bytes(std::span(b)), imbrt::blob::header::kVersion);
}

// What the layout allows (docs/blob-format.md, "Versions").
std::string layout_text(std::uint16_t version) {
  if (imbrt::blob::has_aligned_layout(version)) return "aligned: weights can be read in place";
  return "packed (v1): copy-load only; firmware needs v2 (imb blob upgrade)";
}

// A sentence for the checks whose name alone does not say what to do.
std::string status_hint(imbrt::Status st, const std::vector<std::uint8_t>& bytes) {
  switch (st) {
    case imbrt::Status::unsupported_version:
      return " (format version " + std::to_string(version_of(bytes)) + "; this imb reads " +
             std::to_string(imbrt::blob::kOldestFormatVersion) + ".." + std::to_string(imbrt::blob::kFormatVersion) + ")";
    case imbrt::Status::bad_padding: return " (a v2 padding byte, after an array or in a weight row, is not zero)";
    default: return "";
  }
}

json report(const std::string& file, const std::vector<std::uint8_t>& bytes, const HostBlob& blob) {
  const bool fixed = blob.number_type == NumberType::fixed16;
  json r;
  r["file"] = file;
  r["size"] = bytes.size();
  r["header"] = {{"format_version", version_of(bytes)}, {"layout", layout_text(version_of(bytes))},
                 {"total_size", le32(bytes, imbrt::blob::header::kTotalSize)},
                 {"number_type", fixed ? "fixed16" : "float32"}, {"network_count", blob.networks.size()}};
  r["metadata"] = {{"plant_id", blob.plant_id}, {"control_period_us", blob.control_period_us},
                   {"bridge_horizon_steps", blob.bridge_horizon_steps},
                   {"action_scale", blob.action_scale}, {"provenance", blob.provenance},
                   {"ve_bound", blob.ve_bound}};
  const std::uint32_t stored = blob_crc_trailer(bytes);
  char crc[16];
  std::snprintf(crc, sizeof crc, "0x%08x", stored);
  r["crc"] = {{"stored", crc}, {"ok", stored == imbrt::crc32(std::as_bytes(std::span(bytes).first(bytes.size() - imbrt::blob::kCrcSize)))}};
  r["networks"] = json::array();
  for (const HostNetwork& n : blob.networks) {
    json jn = {{"role", to_string(n.role)}, {"residual", n.residual},
               {"input_dim", n.input_dim()}, {"output_dim", n.output_dim()},
               {"input_offset", n.input_offset}, {"input_scale", n.input_scale},
               {"output_scale", n.output_scale}, {"output_offset", n.output_offset}};
    if (fixed) jn["input_frac_bits"] = n.input_frac_bits;
    jn["layers"] = json::array();
    for (const HostLayer& l : n.layers) {
      json jl = {{"in", l.in}, {"out", l.out}, {"activation", to_string(l.activation)},
                 {"weight", stats(l.weight)}, {"bias", stats(l.bias)}};
      if (fixed) {
        jl["weight_frac_bits"] = l.weight_frac_bits;
        jl["output_frac_bits"] = l.output_frac_bits;
      }
      jn["layers"].push_back(jl);
    }
    r["networks"].push_back(jn);
  }
  return r;
}

std::string vec_text(const json& v) {
  std::string s;
  for (const auto& x : v) {
    char cell[32];
    std::snprintf(cell, sizeof cell, "%s%.6g", s.empty() ? "" : ", ", x.get<double>());
    s += cell;
  }
  return "[" + s + "]";
}

void print_text(const json& r) {
  const auto& h = r["header"];
  const auto& m = r["metadata"];
  std::printf("%s: imbrt blob v%d, %zu bytes, %s, %d network(s), CRC %s %s\n", r["file"].get<std::string>().c_str(),
              h["format_version"].get<int>(), r["size"].get<std::size_t>(),
              h["number_type"].get<std::string>().c_str(), h["network_count"].get<int>(),
              r["crc"]["stored"].get<std::string>().c_str(), r["crc"]["ok"].get<bool>() ? "ok" : "MISMATCH");
  std::printf("plant %s, control period %u us, bridge horizon %d steps, action scale %g\n",
              m["plant_id"].get<std::string>().c_str(), m["control_period_us"].get<unsigned>(),
              m["bridge_horizon_steps"].get<int>(), m["action_scale"].get<double>());
  std::printf("provenance: %s\n", m["provenance"].get<std::string>().c_str());
  if (m["ve_bound"].empty())
    std::printf("VE error bound: none (the runtime keeps its default residual bound)\n");
  else
    std::printf("VE error bound (one step, per state dimension): %s\n", vec_text(m["ve_bound"]).c_str());
  std::printf("layout: %s\n", h["layout"].get<std::string>().c_str());
  for (const auto& n : r["networks"]) {
    std::printf("\nnetwork %s: %d -> %d%s", n["role"].get<std::string>().c_str(), n["input_dim"].get<int>(),
                n["output_dim"].get<int>(), n["residual"].get<bool>() ? ", residual" : "");
    if (n.contains("input_frac_bits")) std::printf(", input Q%d", n["input_frac_bits"].get<int>());
    std::printf("\n  input_offset  %s\n  input_scale   %s\n  output_scale  %s\n  output_offset %s\n",
                vec_text(n["input_offset"]).c_str(), vec_text(n["input_scale"]).c_str(),
                vec_text(n["output_scale"]).c_str(), vec_text(n["output_offset"]).c_str());
    int k = 0;
    for (const auto& l : n["layers"]) {
      std::printf("  layer %d: %3d -> %3d %-8s", k++, l["in"].get<int>(), l["out"].get<int>(),
                  l["activation"].get<std::string>().c_str());
      if (l.contains("weight_frac_bits"))
        std::printf(" w Q%-2d out Q%-2d", l["weight_frac_bits"].get<int>(), l["output_frac_bits"].get<int>());
      for (const char* what : {"weight", "bias"}) {
        const auto& s = l[what];
        std::printf("  %s min %.4g max %.4g mean %.4g std %.4g", what, s["min"].get<double>(),
                    s["max"].get<double>(), s["mean"].get<double>(), s["std"].get<double>());
      }
      std::printf("\n");
    }
  }
}

}  // namespace

int run_inspect(const InspectOptions& opt) {
  const auto bytes = read_file(opt.file);
  HostBlob blob;
  const imbrt::Status st = decode_blob(bytes, blob);
  if (st != imbrt::Status::ok) {
    std::string detail = status_hint(st, bytes);
    if (st == imbrt::Status::crc_mismatch && bytes.size() >= imbrt::blob::kCrcSize) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " (stored 0x%08x, computed 0x%08x)", blob_crc_trailer(bytes),
                    imbrt::crc32(std::as_bytes(std::span(bytes).first(bytes.size() - imbrt::blob::kCrcSize))));
      detail = buf;
    }
    if (opt.json)
      std::printf("%s\n", json{{"file", opt.file}, {"valid", false}, {"check_failed", imbrt::to_string(st)}}
                              .dump(2).c_str());
    throw std::runtime_error(opt.file + ": invalid blob: check failed: " + imbrt::to_string(st) + detail);
  }
  json r = report(opt.file, bytes, blob);
  if (opt.json) {
    r["valid"] = true;
    std::printf("%s\n", r.dump(2).c_str());
  } else {
    print_text(r);
  }
  return 0;
}

}  // namespace imb
