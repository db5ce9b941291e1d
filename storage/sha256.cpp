#include "storage/sha256.h"

#include <openssl/evp.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "core/error.h"

namespace ogns::storage {

Sha256::Sha256() : ctx_(EVP_MD_CTX_new()) {
  if (!ctx_ || EVP_DigestInit_ex(static_cast<EVP_MD_CTX*>(ctx_), EVP_sha256(), nullptr) != 1) {
    throw Error(ErrorCode::kInternal, "SHA-256 initialisation failed (OpenSSL EVP_DigestInit_ex)");
  }
}

Sha256::~Sha256() { EVP_MD_CTX_free(static_cast<EVP_MD_CTX*>(ctx_)); }

void Sha256::update(const void* data, std::size_t size) {
  if (finished_) throw Error(ErrorCode::kInternal, "Sha256::update after finish");
  if (size && EVP_DigestUpdate(static_cast<EVP_MD_CTX*>(ctx_), data, size) != 1) {
    throw Error(ErrorCode::kInternal, "SHA-256 update failed (OpenSSL EVP_DigestUpdate)");
  }
}

Sha256Digest Sha256::finish() {
  Sha256Digest out{};
  unsigned int n = 0;
  if (finished_ || EVP_DigestFinal_ex(static_cast<EVP_MD_CTX*>(ctx_), out.data(), &n) != 1 || n != out.size()) {
    throw Error(ErrorCode::kInternal, "SHA-256 finish failed (OpenSSL EVP_DigestFinal_ex)");
  }
  finished_ = true;
  return out;
}

FileDigest sha256File(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) {
    throw Error(ErrorCode::kIo, std::string("cannot open the file: ") + std::strerror(errno), {.file = path});
  }
  Sha256 h;
  FileDigest out;
  std::vector<unsigned char> buf(1 << 20);
  for (;;) {
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), f.get());
    if (n > 0) {
      h.update(buf.data(), n);
      out.size_bytes += n;
    }
    if (n < buf.size()) {
      if (std::ferror(f.get())) {
        throw Error(ErrorCode::kIo, std::string("read error: ") + std::strerror(errno), {.file = path});
      }
      break;
    }
  }
  out.sha256 = h.finish();
  return out;
}

Sha256Digest sha256Of(std::string_view data) {
  Sha256 h;
  h.update(data);
  return h.finish();
}

std::string toHex(const Sha256Digest& d) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(64, '0');
  for (std::size_t i = 0; i < d.size(); ++i) {
    s[2 * i] = kDigits[d[i] >> 4];
    s[2 * i + 1] = kDigits[d[i] & 0xF];
  }
  return s;
}

bool sha256FromHex(std::string_view hex, Sha256Digest* out) {
  if (hex.size() != 64) return false;
  Sha256Digest d{};
  for (std::size_t i = 0; i < 64; ++i) {
    const char c = hex[i];
    int v = 0;
    if (c >= '0' && c <= '9') v = c - '0';
    else if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') v = c - 'A' + 10;
    else return false;
    d[i / 2] = static_cast<unsigned char>(i % 2 == 0 ? v << 4 : d[i / 2] | v);
  }
  *out = d;
  return true;
}

}  // namespace ogns::storage
