// SHA-256 of bytes, as lowercase hex, for the dossier's title block and the batch index. Backed by
// Nettle (Debian's nettle-dev), a small well-kept library, rather than a hand-written digest.
#pragma once

#include <string>
#include <string_view>

namespace hstcad {

/// Lowercase hex SHA-256 of `bytes`.
std::string sha256_hex(std::string_view bytes);

}  // namespace hstcad
