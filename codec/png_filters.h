// PNG row filters, their estimated bit cost, and row packing: AVX2 with a scalar twin.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace glserve {

constexpr int kPngFilterTypes = 5;  // None, Sub, Up, Average, Paeth
// Row buffers given to these functions have kRowPad zero bytes before the
// first pixel (the "left" and "upper left" of the first pixel are zero, as
// the PNG spec says) and kRowPad bytes of slack after the last: the vector
// code reads and writes whole 32-byte blocks.
constexpr std::size_t kRowPad = 32;

// Bit lengths of residual bytes, in the shape LitLenCode has (png_huffman.h).
struct FilterCost {
    std::array<std::uint8_t, 16> low{}, high{}, group{};
    std::array<std::uint8_t, 256> byte{};  // the same lengths, one per byte, for the scalar path
};

// Writes the residuals of the five filters of `row` (length bytes, bpp bytes
// per pixel) against `prior` (the row above, zeros for the first row) into
// out[0..4], and the sum of their bit lengths under `cost` into costs[0..4]
// (one pass: the residuals are costed while still in registers).
void filterRow(const std::uint8_t* row, const std::uint8_t* prior, std::size_t length, int bpp, const FilterCost& cost,
               std::uint8_t* const out[kPngFilterTypes], std::uint64_t costs[kPngFilterTypes], bool simd);

// mask bit i (64 per word) is set where data[i] != 0, and for every i >= size
// in the last word: runs of zeros end at the row's end without a bounds test.
void nonzeroMask(const std::uint8_t* data, std::size_t size, std::uint64_t* mask, bool simd);

// Copies `width` pixels of srcChannels bytes into dst with dstChannels (4 -> 3 drops alpha).
void packRow(const std::uint8_t* src, int width, int srcChannels, int dstChannels, std::uint8_t* dst, bool simd);

// Whether every 4th byte (alpha of RGBA) of `pixels` RGBA pixels is 255.
bool alphaIsOpaque(const std::uint8_t* rgba, std::size_t pixels, bool simd);

}  // namespace glserve
