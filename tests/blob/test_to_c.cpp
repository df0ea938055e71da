// `imb blob to-c` output: the generated source (made at build time by the
// built imb from tests/data/example_actor_float.imb, see CMakeLists.txt) is
// compiled into this test, and its array must equal the file's bytes.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "example_blob_embedded.h"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/c_array_writer.hpp"

namespace {

TEST(ToC, EmbeddedArrayEqualsTheFileBytes) {
  const auto file = imb::read_file(std::string(IMB_TEST_DATA_DIR) + "/example_actor_float.imb");
  ASSERT_EQ(example_blob_len, file.size());
  ASSERT_EQ(sizeof(example_blob), file.size());
  EXPECT_EQ(std::memcmp(example_blob, file.data(), file.size()), 0);
}

TEST(ToC, ArrayIsFourByteAlignedAndAValidBlob) {
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(example_blob) % 4, 0u);
  imb::HostBlob decoded;
  EXPECT_EQ(imb::decode_blob({example_blob, example_blob_len}, decoded), imbrt::Status::ok);
}

TEST(ToC, RendersEveryByteOnce) {
  const std::vector<std::uint8_t> bytes = {0x00, 0xff, 0x10, 0xab};
  const auto c = imb::render_c_array(bytes, "tiny", "tiny.h", "tiny.imb");
  EXPECT_NE(c.source.find("0x00, 0xff, 0x10, 0xab,"), std::string::npos);
  EXPECT_NE(c.source.find("const unsigned int tiny_len = 4u;"), std::string::npos);
  EXPECT_NE(c.source.find("#include \"tiny.h\""), std::string::npos);
  EXPECT_NE(c.header.find("extern const unsigned char tiny[4];"), std::string::npos);
}

TEST(ToC, IdentifiersFromPaths) {
  EXPECT_EQ(imb::c_identifier_from_path("dir/example_actor-float.imb"), "example_actor_float");
  EXPECT_EQ(imb::c_identifier_from_path("7up.imb"), "blob_7up");  // "_7up" is reserved at file scope
  EXPECT_EQ(imb::c_identifier_from_path("int.imb"), "blob_int");
  EXPECT_EQ(imb::c_identifier_from_path("__a--b_.imb"), "a_b");
  EXPECT_EQ(imb::c_identifier_from_path("-.imb"), "blob");
  EXPECT_EQ(imb::c_array_name_problem("fw_blob"), "");
  EXPECT_NE(imb::c_array_name_problem("x_").find("x__len"), std::string::npos);
  EXPECT_NE(imb::c_array_name_problem("_Bool").find("reserved"), std::string::npos);
  EXPECT_NE(imb::c_array_name_problem("or_eq").find("keyword"), std::string::npos);
  EXPECT_TRUE(imb::is_c_identifier("blob_1"));
  EXPECT_FALSE(imb::is_c_identifier("1blob"));
  EXPECT_FALSE(imb::is_c_identifier("a-b"));
  EXPECT_FALSE(imb::is_c_identifier(""));
}

}  // namespace
