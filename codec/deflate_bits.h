// A 64-bit little-endian bit writer for DEFLATE streams, into a caller-owned buffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace glserve {

// DEFLATE packs codes from the least significant bit up. put() adds up to 56
// bits; flush() must follow at most every 56 - 7 bits and stores 8 bytes at
// once (so the buffer needs 8 bytes of slack past the last byte written),
// advancing by whole bytes only: no branch per code.
struct BitWriter {
    std::uint8_t* data = nullptr;
    std::size_t position = 0;  // bytes completed
    std::uint64_t pending = 0;
    unsigned count = 0;        // bits in `pending`

    void put(std::uint64_t bits, unsigned length) {
        pending |= bits << count;
        count += length;
    }
    void flush() {
        std::memcpy(data + position, &pending, 8);
        position += count >> 3;
        pending >>= count & 56u;
        count &= 7u;
    }
    void write(std::uint64_t bits, unsigned length) {
        put(bits, length);
        flush();
    }
    void alignToByte() {
        if (count % 8 != 0) write(0, 8 - count % 8);
    }
};

}  // namespace glserve
