// quakes/io/sha256.h -- the toolkit's name for formats/sha256.h (SHA-256 as 64 hex digits).
#pragma once

#include "formats/sha256.h"

namespace quakes {
using formats::sha256_file;
using formats::sha256_hex;
}  // namespace quakes
