#pragma once
// Renders bytes as a C/C++ translation unit with a 4-byte-aligned const array,
// plus the matching header, for firmware that has no filesystem. The output
// compiles as C11 and as C++ (extern "C" linkage in both).
#include <cstdint>
#include <span>
#include <string>

namespace imb {

struct CArraySources {
  std::string header;  // declarations of NAME and NAME_len
  std::string source;  // the definitions; includes header_file_name
};

// `name` must be a valid C identifier; `origin` is quoted in a comment.
CArraySources render_c_array(std::span<const std::uint8_t> bytes, const std::string& name,
                             const std::string& header_file_name, const std::string& origin);

// File stem turned into a C identifier: non-alphanumerics become '_', a
// leading digit gets a '_' prefix. "example_actor_float.imb" -> "example_actor_float".
std::string c_identifier_from_path(const std::string& path);
bool is_c_identifier(const std::string& s);

}  // namespace imb
