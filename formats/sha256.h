// formats/sha256.h -- SHA-256 of a byte string or a file (OpenSSL's libcrypto), as 64
// lowercase hex digits: the input checksum of every catalog and the checkpoint contents' checksums,
// comparable with `sha256sum`.
#pragma once

#include <cstdint>
#include <string>

namespace formats {

std::string sha256_hex(const std::string& bytes);
// Reads the file in blocks; throws formats::FormatError if it cannot be read. bytes_read
// receives its size.
std::string sha256_file(const std::string& path, std::int64_t* bytes_read = nullptr);

}  // namespace formats
