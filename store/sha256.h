// SHA-256 (OpenSSL's), fed in pieces: model ids, and the checksum of a baked file.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace glserve {

class Sha256 {
public:
    using Digest = std::array<std::uint8_t, 32>;

    Sha256();
    ~Sha256();
    Sha256(const Sha256&) = delete;
    Sha256& operator=(const Sha256&) = delete;

    void update(std::span<const std::uint8_t> bytes);
    void update(std::string_view text);
    // The digest of everything given; the object may not be fed after.
    Digest finish();

    static std::string hex(const Digest& digest);

private:
    struct Context;
    std::unique_ptr<Context> context_;
};

std::string sha256Hex(std::span<const std::uint8_t> bytes);

// Whether `text` is 64 lowercase hexadecimal digits: the form of a model id.
bool isSha256Hex(std::string_view text);

}  // namespace glserve
