// The committed results measured on tests/data/trained_cartpole.imb must have
// been measured on the blob that is there now: replacing the blob without
// rerunning a campaign fails here. Results kept from earlier blobs name their
// CRC-32, and TRAINED.md lists those CRCs as earlier blobs.
#include "core/base/crc32.hpp"
#include "core/blob/blob_reader.hpp"
#include "tests/docs/markdown_tables.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <regex>
#include <set>

namespace imb::doc_test {
namespace {

namespace fs = std::filesystem;
using imbrt::BlobView;
using imbrt::crc32;
using imbrt::parse_blob;
using imbrt::Status;
namespace blob = imbrt::blob;

std::vector<std::byte> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(chars.size());
  std::memcpy(bytes.data(), chars.data(), chars.size());
  return bytes;
}

struct TrainedBlob {
  std::vector<std::byte> bytes;
  std::string provenance;
  std::string crc;  // the CRC-32 trailer as the results print it, 0x%08x
};

TrainedBlob trained_blob() {
  TrainedBlob t;
  t.bytes = read_bytes(kRoot + "/tests/data/trained_cartpole.imb");
  BlobView view;
  EXPECT_EQ(parse_blob(std::span<const std::byte>(t.bytes), view), Status::ok);
  const auto& p = view.metadata.provenance;
  t.provenance.assign(p.data(), strnlen(p.data(), p.size()));
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%08x",
                crc32(std::span<const std::byte>(t.bytes).first(t.bytes.size() - blob::kCrcSize)));
  t.crc = hex;
  return t;
}

std::vector<std::string> lines_of(const std::string& text) { return split(text, '\n'); }

std::vector<fs::path> result_documents() {
  std::vector<fs::path> docs;
  for (const auto& e : fs::recursive_directory_iterator(kRoot + "/bench/results"))
    if (e.is_regular_file() && e.path().extension() == ".md") docs.push_back(e.path());
  std::sort(docs.begin(), docs.end());
  return docs;
}

TEST(TrainedBlob, IsTheCommittedRunsBestImb) {
  const std::string doc = slurp(kRoot + "/tests/data/TRAINED.md");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(doc, m, std::regex("`(bench/results/training/[^`]+/best\\.imb)`")))
      << "TRAINED.md names no run folder's best.imb";
  const auto run_blob = read_bytes(kRoot + "/" + m[1].str());
  ASSERT_FALSE(run_blob.empty()) << m[1];
  EXPECT_TRUE(run_blob == trained_blob().bytes) << "tests/data/trained_cartpole.imb is not " << m[1];
}

TEST(TrainedBlob, CampaignsOnItRanOnThisBlob) {
  // A campaign.md names its blob and the blob's provenance; a quantised twin's ends in " +quantized".
  const TrainedBlob t = trained_blob();
  int checked = 0;
  for (const fs::path& path : result_documents()) {
    for (const std::string& line : lines_of(slurp(path.string()))) {
      if (line.rfind("- blob: `", 0) != 0 || line.find("provenance: `") == std::string::npos) continue;
      const bool fixed16 = line.find("trained_cartpole_fixed16.imb`") != std::string::npos;
      if (!fixed16 && line.find("`tests/data/trained_cartpole.imb`") == std::string::npos) continue;
      const std::string expected = "provenance: `" + t.provenance + (fixed16 ? " +quantized`" : "`");
      EXPECT_NE(line.find(expected), std::string::npos) << path << ": " << line << "\nexpected " << expected;
      ++checked;
    }
  }
  EXPECT_GE(checked, 4);  // campaign/, campaign/fixed16/, hil/inprocess-1000/{float,fixed16}/
}

TEST(TrainedBlob, EveryCrcQuotedBesideItIsThisBlobsOrAnEarlierOne) {
  const TrainedBlob t = trained_blob();
  const std::string doc = slurp(kRoot + "/tests/data/TRAINED.md");
  const auto earlier_at = doc.find("Earlier blobs");
  ASSERT_NE(earlier_at, std::string::npos) << "TRAINED.md lists no earlier blobs";
  std::set<std::string> earlier;
  const std::regex hex("0x[0-9a-f]{8}");
  const std::string tail = doc.substr(earlier_at);
  for (std::sregex_iterator i(tail.begin(), tail.end(), hex), end; i != end; ++i) earlier.insert(i->str());
  EXPECT_EQ(earlier.count(t.crc), 0u) << "TRAINED.md lists the current blob as an earlier one";
  // `imb hil` and `imb deploy` print the blob's name, then its CRC (a Fixed16 twin's follows later).
  const std::regex quoted("trained_cartpole\\.imb`, CRC-32 (?:trailer )?\\*\\*(0x[0-9a-f]{8})\\*\\*");
  int current = 0;
  for (const fs::path& path : result_documents()) {
    for (const std::string& line : lines_of(slurp(path.string()))) {
      for (std::sregex_iterator i(line.begin(), line.end(), quoted), end; i != end; ++i) {
        const std::string crc = (*i)[1].str();
        if (crc == t.crc) ++current;
        else EXPECT_EQ(earlier.count(crc), 1u) << path << " quotes " << crc << ", neither " << t.crc
                                               << " nor an earlier blob of TRAINED.md";
      }
    }
  }
  EXPECT_GT(current, 0) << "no result names the current blob's CRC " << t.crc;
}

}  // namespace
}  // namespace imb::doc_test
