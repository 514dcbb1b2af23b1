// The literal/length Huffman code of the fast PNG encoder, shaped for SIMD cost lookups.
#pragma once

#include <array>
#include <cstdint>

namespace glserve {

// Symbols of DEFLATE's literal/length alphabet: 0..255 bytes, 256 end of block, 257..285 lengths.
constexpr int kLitLenSymbols = 286;

// Computes code lengths (1..maxLength[i]) for n symbols of nonzero frequency
// that minimise the coded size approximately and form a complete prefix code
// (Kraft sum exactly 1, which zlib's inflate requires). n <= 128.
void limitedCodeLengths(const std::uint64_t* frequency, const std::uint8_t* maxLength, int n, std::uint8_t* length);

// A literal/length code whose byte symbols 16..239 share one length per
// group of 16 (16..31, 32..47, ...): the length of a byte is then a 16-entry
// lookup by its low nibble (bytes 0..15 and 240..255, the small residuals) or
// by its high nibble (the groups), which one PSHUFB each does for 32 bytes.
struct LitLenCode {
    std::array<std::uint8_t, kLitLenSymbols> length{};
    std::array<std::uint16_t, kLitLenSymbols> bits{};  // bit-reversed: DEFLATE writes codes from their top bit
    std::array<std::uint8_t, 16> lowLength{};          // bytes 0..15
    std::array<std::uint8_t, 16> highLength{};         // bytes 240..255
    std::array<std::uint8_t, 16> groupLength{};        // bytes 16g..16g+15, g = 1..14
};

// Builds the shaped code from symbol counts (any may be zero: every symbol
// stays codable, since rows not sampled may hold any byte).
LitLenCode buildLitLenCode(const std::array<std::uint64_t, kLitLenSymbols>& counts);

// Canonical codes (RFC 1951 3.2.2), bit-reversed, for n lengths of at most 15.
void canonicalCodes(const std::uint8_t* length, int n, std::uint16_t* bits);

}  // namespace glserve
