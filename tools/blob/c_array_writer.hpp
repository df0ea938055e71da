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

// Why `name` cannot name the array, or "" if it can: it must be a C
// identifier, no C or C++ keyword, and not reserved at file scope (no leading
// underscore, no double underscore), nor may NAME_len or the header guard be.
std::string c_array_name_problem(const std::string& name);

// File stem turned into a name c_array_name_problem accepts: non-alphanumerics
// become one '_' (none at either end); a name still refused (a keyword, a
// leading digit, nothing left) gets the prefix "blob_".
// "example_actor-float.imb" -> "example_actor_float", "int.imb" -> "blob_int".
std::string c_identifier_from_path(const std::string& path);
bool is_c_identifier(const std::string& s);  // the syntax only

}  // namespace imb
