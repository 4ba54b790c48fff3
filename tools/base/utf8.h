#pragma once
// UTF-8 validity of input text. Names from input files (part ids, frame names, URDF links)
// end up in JSON and HTML output, which must be valid UTF-8, so text is checked where it
// enters.

#include <optional>
#include <string>
#include <string_view>

namespace asmv {

/// The byte offset of the first byte of `text` that does not belong to a well-formed UTF-8
/// sequence (overlong forms, surrogates and code points past U+10FFFF are not), or nullopt.
std::optional<size_t> FirstInvalidUtf8(std::string_view text);

/// Throws asmv::Error "name:line:column: not valid UTF-8 text (byte 0xNN)" at the first
/// invalid byte of `text`, the contents of the input called `name`.
void RequireUtf8(std::string_view text, const std::string& name);

}  // namespace asmv
