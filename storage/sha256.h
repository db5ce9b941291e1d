#pragma once
// SHA-256 (FIPS 180-4) through OpenSSL's EVP interface: the identity of every
// ingested file (its bytes as received) and the checksum of its archived copy.
// Streaming: update() any number of times, then finish(); memory is constant.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace ogns::storage {

using Sha256Digest = std::array<unsigned char, 32>;

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(const void* data, std::size_t size);
  void update(std::string_view s) { update(s.data(), s.size()); }
  // The digest of everything passed so far; the object can't be updated afterwards.
  Sha256Digest finish();

 private:
  void* ctx_ = nullptr;  // EVP_MD_CTX
  bool finished_ = false;
};

struct FileDigest {
  Sha256Digest sha256{};
  std::uint64_t size_bytes = 0;
};

// Hashes a file in 1 MiB reads. Throws Error(kIo) naming the file when it
// cannot be read.
FileDigest sha256File(const std::string& path);
Sha256Digest sha256Of(std::string_view data);

// Lower-case hexadecimal (64 characters) and back; fromHex returns false for
// anything that is not 64 hex digits.
std::string toHex(const Sha256Digest& d);
bool sha256FromHex(std::string_view hex, Sha256Digest* out);

}  // namespace ogns::storage
