// The input policy's parts one by one: read_input_file's refusals
// (tools/common/input_file.hpp), the TOML nesting bound at its exact edge
// (tools/common/toml_file.hpp) and naming_file's exact naming of a file
// (tools/common/cli_error.hpp).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "tools/common/cli_error.hpp"
#include "tools/common/input_file.hpp"
#include "tools/common/toml_file.hpp"

namespace imb {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(IMB_TEST_TMP_DIR) / "input_file" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// what() of the exception `fn` throws, or "(no error)".
std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(InputFile, ReadsARegularFileWhole) {
  const fs::path f = fresh_dir("regular") / "x.csv";
  const std::string text = std::string("a,b\n") + std::string(200000, 'x') + '\0' + "tail";
  std::ofstream(f, std::ios::binary) << text;
  EXPECT_EQ(read_input_file(f.string(), input_kind::kCsv), text);
  EXPECT_EQ(read_input_file_if_present(f.string(), input_kind::kCsv).value(), text);
}

TEST(InputFile, RefusesWhatIsNotARegularFileNamingIt) {
  const fs::path dir = fresh_dir("kinds");
  ASSERT_EQ(mkfifo((dir / "fifo").c_str(), 0600), 0);
  const std::string d = dir.string(), fifo = (dir / "fifo").string();
  EXPECT_EQ(error_of([&] { read_input_file(d, input_kind::kToml); }), d + ": not a regular file (a directory)");
  EXPECT_EQ(error_of([&] { read_input_file(fifo, input_kind::kBlob); }), fifo + ": not a regular file (a FIFO)");
  EXPECT_EQ(error_of([&] { read_input_file("/dev/null", input_kind::kCsv); }),
            "/dev/null: not a regular file (a character device)");
  // Only absence is optional: a directory where a file may be is still refused.
  EXPECT_EQ(error_of([&] { read_input_file_if_present(d, input_kind::kText); }),
            d + ": not a regular file (a directory)");
  try {
    read_input_file(fifo, input_kind::kJson);
    ADD_FAILURE() << "a FIFO was read";
  } catch (const cli::FileError& e) {
    EXPECT_EQ(e.file, fifo);
  }
}

TEST(InputFile, MissingFileIsNamedAndOptionallyAbsent) {
  const std::string missing = (fresh_dir("missing") / "nothing.toml").string();
  EXPECT_EQ(error_of([&] { read_input_file(missing, input_kind::kToml); }),
            "cannot open " + missing + ": No such file or directory");
  EXPECT_FALSE(read_input_file_if_present(missing, input_kind::kToml).has_value());
}

TEST(InputFile, RefusesAFileOverItsKindsLimitFromItsSize) {
  const fs::path dir = fresh_dir("limit");
  const fs::path exact = dir / "exact.toml", over = dir / "over.toml";
  std::ofstream(exact).close();
  std::ofstream(over).close();
  fs::resize_file(exact, input_kind::kToml.max_bytes);
  fs::resize_file(over, input_kind::kToml.max_bytes + 1);
  EXPECT_EQ(read_input_file(exact.string(), input_kind::kToml).size(), input_kind::kToml.max_bytes);
  EXPECT_EQ(error_of([&] { read_input_file(over.string(), input_kind::kToml); }),
            over.string() + ": 1048577 bytes, larger than a TOML file may be (1 MiB)");
}

// The class stays closed: no host reader opens a file on its own (only /proc
// files, which are not regular files of a known size, may).
TEST(InputFile, EveryHostReaderGoesThroughThePolicy) {
  std::vector<std::string> bypasses;
  for (const char* area : {"tools", "targets"}) {
    for (const auto& e : fs::recursive_directory_iterator(fs::path(IMBRT_SOURCE_DIR) / area)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".cpp" && ext != ".hpp") continue;
      std::ifstream in(e.path());
      int n = 0;
      for (std::string line; std::getline(in, line);) {
        ++n;
        const bool opens = line.find("std::ifstream") != std::string::npos ||
                           line.find("toml::parse_file") != std::string::npos;
        if (opens && line.find("\"/proc/") == std::string::npos)
          bypasses.push_back(e.path().string() + ":" + std::to_string(n));
      }
    }
  }
  EXPECT_TRUE(bypasses.empty()) << "read through imb::read_input_file (tools/common/input_file.hpp): "
                                << ::testing::PrintToString(bypasses);
}

TEST(InputFile, BlobLimitIsTheFormatsLargestBlob) {
  // Eight networks of eight float32 256x256 layers: about 16 MiB, under the u32 total_size.
  EXPECT_GT(input_kind::kBlob.max_bytes, 8u * 8u * 256u * 256u * 4u);
  EXPECT_LT(input_kind::kBlob.max_bytes, 8u * 8u * 257u * 257u * 4u);
  // docs/cli.md's limit table quotes it, with thousands separators.
  std::string grouped = std::to_string(input_kind::kBlob.max_bytes);
  for (int at = static_cast<int>(grouped.size()) - 3; at > 0; at -= 3)
    grouped.insert(static_cast<std::size_t>(at), ",");
  const std::string doc = read_input_file(std::string(IMBRT_SOURCE_DIR) + "/docs/cli.md", input_kind::kText);
  EXPECT_NE(doc.find("| blob | " + grouped + " bytes |"), std::string::npos) << grouped;
}

// "PATH line N: nesting deeper than 32 levels", or "" when `text` is accepted.
std::string nesting_error(const std::string& text) {
  try {
    toml_file::check_nesting("t.toml", text);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

std::string dotted(int n) { return "a" + repeat(".a", n - 1); }

// Every form at exactly the limit is accepted, one level more refused; the
// depths are those of the tree toml++ builds (a header's tables, then its key).
TEST(TomlNesting, EveryFormIsBoundedAtExactly32Levels) {
  const std::string refused = "t.toml line 1: nesting deeper than 32 levels";
  const std::function<std::string(int)> forms[] = {
      [](int n) { return "[" + dotted(n) + "]\n"; },
      [](int n) { return "[" + dotted(n - 1) + "]x = 1\n"; },
      [](int n) { return "[[" + dotted(n - 1) + "]]\n"; },
      [](int n) { return dotted(n) + " = 1\n"; },
      [](int n) { return "x = " + repeat("[", n - 1) + "1" + repeat("]", n - 1) + "\n"; },
      [](int n) { return "x = " + repeat("{a = ", n - 1) + "1" + repeat("}", n - 1) + "\n"; },
      [](int n) { return "x = {" + dotted(n - 1) + " = 1}\n"; },
      [](int n) { return "x = [{" + dotted(n - 2) + " = 1}, {}]\n"; },
  };
  for (const auto& form : forms) {
    EXPECT_EQ(nesting_error(form(32)), "") << form(32);
    EXPECT_EQ(nesting_error(form(33)), refused) << form(33);
  }
}

TEST(TomlNesting, StringsAndCommentsDoNotCountAndLinesAreRight) {
  const std::string brackets = repeat("[{.", 100);
  EXPECT_EQ(nesting_error("x = \"" + brackets + "\\\"" + brackets + "\"\ny = '" + brackets + "'\n# " + brackets +
                          "\n[\"" + brackets + "\"]\n"),
            "");
  EXPECT_EQ(nesting_error("x = \"\"\"\n" + brackets + "\n\"\"\"\ny = '''\n" + brackets + "\n'''\n" + dotted(33) +
                          " = 1\n"),
            "t.toml line 7: nesting deeper than 32 levels");
  EXPECT_EQ(nesting_error("x = [\n  # " + brackets + "\n" + repeat("[\n", 30) + "1" + repeat("]", 30) + "]\n"), "");
  EXPECT_EQ(nesting_error("x = [\n" + repeat("[\n", 31) + "1" + repeat("]", 31) + "]\n"),
            "t.toml line 32: nesting deeper than 32 levels");
}

TEST(TomlNesting, TheProjectsOwnTomlFilesAreAccepted) {
  int files = 0;
  for (auto it = fs::recursive_directory_iterator(IMBRT_SOURCE_DIR); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name == "build" || name.front() == '.')) it.disable_recursion_pending();
    if (it->path().extension() != ".toml" || !it->is_regular_file()) continue;
    EXPECT_NO_THROW(toml_file::parse_strict(it->path().string())) << it->path();
    ++files;
  }
  EXPECT_GT(files, 10);
}

TEST(NamingFile, NamesTheFileUnlessTheMessageStartsWithIt) {
  auto named = [](const std::string& path, const std::string& what) {
    return error_of([&] { cli::naming_file(path, [&] { throw std::runtime_error(what); }); });
  };
  // A file named `a`: "truncated" contains an 'a', yet does not name the file.
  EXPECT_EQ(named("a", "truncated: blob refused by the reader"), "a: truncated: blob refused by the reader");
  EXPECT_EQ(named("a", "ab: bad"), "a: ab: bad");
  EXPECT_EQ(named("x.toml", "loading x.toml failed"), "x.toml: loading x.toml failed");
  EXPECT_EQ(named("a", "a: bad_magic"), "a: bad_magic");
  EXPECT_EQ(named("c.toml", "c.toml:3: unknown config key 'x'"), "c.toml:3: unknown config key 'x'");
  EXPECT_EQ(named("c.toml", "c.toml line 2: nesting deeper than 32 levels"),
            "c.toml line 2: nesting deeper than 32 levels");
  const std::string cannot = error_of([] {
    cli::naming_file("a", [] { throw cli::FileError("a", "cannot open a: No such file or directory"); });
  });
  EXPECT_EQ(cannot, "cannot open a: No such file or directory");
  EXPECT_THROW(cli::naming_file("a", [] { throw cli::UsageError("bad flag"); }), cli::UsageError);
}

}  // namespace
}  // namespace imb
