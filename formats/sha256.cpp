#include "formats/sha256.h"

#include <openssl/evp.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "formats/record.h"

namespace formats {
namespace {

// One SHA-256 through OpenSSL's EVP digest interface. Its calls fail only when OpenSSL
// cannot allocate or has no SHA-256 (a broken installation), not for any input.
class Digest {
 public:
  Digest() : m_ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free) {
    if (!m_ctx || EVP_DigestInit_ex(m_ctx.get(), EVP_sha256(), nullptr) != 1) fail("start");
  }

  void update(const void* p, std::size_t n) {
    if (EVP_DigestUpdate(m_ctx.get(), p, n) != 1) fail("update");
  }

  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    if (EVP_DigestFinal_ex(m_ctx.get(), md, &n) != 1) fail("finish");
    static const char* digits = "0123456789abcdef";
    std::string out;
    for (unsigned int i = 0; i < n; ++i) {
      out.push_back(digits[md[i] >> 4]);
      out.push_back(digits[md[i] & 0xf]);
    }
    return out;
  }

 private:
  [[noreturn]] static void fail(const char* what) {
    throw std::runtime_error(std::string("OpenSSL could not ") + what + " a SHA-256 digest");
  }

  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> m_ctx;
};

struct CloseFile {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

std::string sha256_hex(const std::string& bytes) {
  Digest d;
  d.update(bytes.data(), bytes.size());
  return d.hex();
}

std::string sha256_file(const std::string& path, std::int64_t* bytes_read) {
  const std::unique_ptr<std::FILE, CloseFile> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw formats::FormatError(path + ": cannot open to checksum: " + std::strerror(errno));
  std::FILE* f = file.get();
  Digest d;
  std::vector<unsigned char> buf(1 << 20);
  std::int64_t total = 0;
  for (;;) {
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), f);
    d.update(buf.data(), n);
    total += static_cast<std::int64_t>(n);
    if (n < buf.size()) break;  // end of file or a read error, told apart below
  }
  if (std::ferror(f) != 0) throw formats::FormatError(path + ": read error while checksumming");
  if (bytes_read) *bytes_read = total;
  return d.hex();
}

}  // namespace formats
