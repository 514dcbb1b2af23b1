// The CPU mip chain: level sizes by the GL ES 3.0 rule (level k is max(1, floor(w / 2^k)) by
// max(1, floor(h / 2^k)), down to 1x1: floor(log2(max(w, h))) + 1 levels), and the 2x2 box filter's
// values on a tiny known image, worked out by hand.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "model/mip_chain.h"

namespace glserve {
namespace {

std::vector<std::pair<int, int>> sizes(const std::vector<TextureLevel>& levels) {
    std::vector<std::pair<int, int>> out;
    for (const auto& l : levels) {
        out.emplace_back(l.width, l.height);
        EXPECT_EQ(l.rgba.size(), static_cast<std::size_t>(l.width) * l.height * 4);
    }
    return out;
}

using Sizes = std::vector<std::pair<int, int>>;

TEST(MipChain, NonPowerOfTwoLevelsFloorEachSideDownToOne) {
    // 5x3: floor(log2 5) + 1 = 3 levels: 5x3, floor(5/2) x floor(3/2) = 2x1, 1x max(1, 0) = 1x1.
    EXPECT_EQ(sizes(buildMipChain(Image(5, 3, 4))), (Sizes{{5, 3}, {2, 1}, {1, 1}}));
    // 1x7: 1x7, 1x3, 1x1 (floor(log2 7) + 1 = 3).
    EXPECT_EQ(sizes(buildMipChain(Image(1, 7, 3))), (Sizes{{1, 7}, {1, 3}, {1, 1}}));
    // 6x10: floor(log2 10) + 1 = 4: 6x10, 3x5, 1x2, 1x1.
    EXPECT_EQ(sizes(buildMipChain(Image(6, 10, 4))), (Sizes{{6, 10}, {3, 5}, {1, 2}, {1, 1}}));
    // 1x1 is its own whole chain.
    EXPECT_EQ(sizes(buildMipChain(Image(1, 1, 4))), (Sizes{{1, 1}}));
    // 256x256 (the built-in textures): 9 levels, 256 ... 1.
    EXPECT_EQ(buildMipChain(Image(256, 256, 4)).size(), 9u);
}

TEST(MipChain, LevelsAverageTwoByTwoBlocksOfTheLevelAbove) {
    // A 4x2 RGB image, red bytes:   row 0:   0  40  80 120
    //                                row 1: 160 200 240 255
    // Level 0 is byte / 255; no alpha in the image -> alpha 1.
    // Level 1 (2x1): left  = (0 + 40 + 160 + 200) / 4 / 255 = 400 / 1020 = 0.3921569
    //                right = (80 + 120 + 240 + 255) / 4 / 255 = 695 / 1020 = 0.6813725
    // Level 2 (1x1): (400 + 695) / 2040 = 1095 / 2040 = 0.5367647.
    // Green is 255 - red and averages to 1 - (the red average); blue is 0 throughout.
    Image image(4, 2, 3);
    const int red[2][4] = {{0, 40, 80, 120}, {160, 200, 240, 255}};
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            std::uint8_t* p = image.at(x, y);
            p[0] = static_cast<std::uint8_t>(red[y][x]);
            p[1] = static_cast<std::uint8_t>(255 - red[y][x]);
            p[2] = 0;
        }
    const std::vector<TextureLevel> levels = buildMipChain(image);
    ASSERT_EQ(levels.size(), 3u);
    constexpr double tol = 1e-6;  // float
    EXPECT_NEAR(levels[0].at(1, 0)[0], 40.0 / 255, tol);
    EXPECT_NEAR(levels[0].at(3, 1)[0], 1.0, tol);
    EXPECT_EQ(levels[0].at(2, 1)[3], 1.0f);
    EXPECT_NEAR(levels[1].at(0, 0)[0], 400.0 / 1020, tol);
    EXPECT_NEAR(levels[1].at(1, 0)[0], 695.0 / 1020, tol);
    EXPECT_NEAR(levels[1].at(1, 0)[1], 1.0 - 695.0 / 1020, tol);
    EXPECT_NEAR(levels[1].at(1, 0)[2], 0.0, tol);
    EXPECT_NEAR(levels[2].at(0, 0)[0], 1095.0 / 2040, tol);
    EXPECT_NEAR(levels[2].at(0, 0)[3], 1.0, tol);
}

TEST(MipChain, RgbaAlphaIsAveragedToo) {
    // 2x2 RGBA, alpha bytes 0, 51, 102, 255 -> 0, 0.2, 0.4, 1.0 -> level 1: (0 + 0.2 + 0.4 + 1) / 4 = 0.4.
    Image image(2, 2, 4);
    const std::uint8_t alpha[4] = {0, 51, 102, 255};
    for (int i = 0; i < 4; ++i) image.at(i % 2, i / 2)[3] = alpha[i];
    const std::vector<TextureLevel> levels = buildMipChain(image);
    ASSERT_EQ(levels.size(), 2u);
    EXPECT_NEAR(levels[1].at(0, 0)[3], 0.4, 1e-6);
}

}  // namespace
}  // namespace glserve
