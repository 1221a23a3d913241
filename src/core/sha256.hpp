// SHA-256 (OpenSSL libcrypto) for provenance and content hashes.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace cf {

// Lower-case hex digest (64 characters) of `data`.
std::string sha256_hex(std::string_view data);

// Incremental hashing, for hashing several inputs in a fixed order.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(std::string_view data);
  std::string hex_digest();  // finalises; call once

 private:
  void* ctx_;
};

}  // namespace cf
