// Frame-error metrics on tiny crafted frames, expected values worked out by hand:
// RMSE = sqrt(sum of squared channel errors / (3 * pixels)), max = the largest channel error,
// PSNR = 20 log10(1 / RMSE); interior = the pixel's 3x3 neighbourhood fully covered by one face;
// edge = any other pixel within one pixel of a covered one; the rest (background) is not counted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "reference/frame_error.h"

namespace glserve {
namespace {

// A reference frame of one color, with coverage and face chosen per pixel.
ReferenceFrame flatReference(int w, int h, double value) {
    ReferenceFrame r;
    r.width = w;
    r.height = h;
    r.color.assign(static_cast<std::size_t>(w) * h, glm::dvec3(value));
    r.coverage.assign(r.color.size(), 0.0);
    r.face.assign(r.color.size(), ReferenceFrame::kMixedFaces);
    return r;
}

void cover(ReferenceFrame& r, int x, int y, int face, double coverage = 1.0) {
    const std::size_t i = static_cast<std::size_t>(y) * r.width + x;
    r.coverage[i] = coverage;
    r.face[i] = coverage >= 1.0 ? face : ReferenceFrame::kMixedFaces;
}

Image flatImage(int w, int h, std::uint8_t value) {
    Image image(w, h, 4);
    for (auto& b : image.pixels) b = value;
    return image;
}

TEST(FrameError, SplitsInteriorEdgeAndBackgroundAndMeasuresEach) {
    // 6x5 frame; columns 0..3 covered by face 0, columns 4..5 background.
    //   interior: x in 1..2 (x = 3 sees column 4), y in 1..3  -> 2 * 3 = 6 pixels;
    //   edge: the other 4*5 - 6 = 14 covered pixels, plus column 4 (next to column 3): 5 -> 19;
    //   column 5 is two pixels from the model: not counted at all.
    ReferenceFrame ref = flatReference(6, 5, 100.0 / 255);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 4; ++x) cover(ref, x, y, 0);
    Image frame = flatImage(6, 5, 100);
    frame.at(1, 1)[0] = 103;  // interior, red +3/255
    frame.at(2, 3)[1] = 99;   // interior, green -1/255
    frame.at(4, 0)[2] = 110;  // edge (background next to the model), blue +10/255
    frame.at(5, 2)[0] = 255;  // background: ignored
    const FrameError e = compareWithReference(frame, ref, ref);

    // Interior: 6 px, 18 channels, squared errors 3^2 + 1^2 = 10 (in 1/255^2):
    //   RMSE = sqrt(10 / 18) / 255 = 0.745356/255; PSNR = 20 log10(255 / 0.745356) = 50.6835 dB;
    //   max = 3/255; over 1/255: only the +3 pixel (the -1 one is exactly 1/255, not more) -> 1/6; over 2/255 -> 1/6.
    EXPECT_EQ(e.interior.pixels, 6u);
    EXPECT_NEAR(e.interior.maxAbs * 255, 3.0, 1e-9);
    EXPECT_NEAR(e.interior.rmse * 255, 0.7453560, 1e-6);
    EXPECT_NEAR(e.interior.psnrDb, 50.68353, 1e-4);
    EXPECT_NEAR(e.interior.over1, 1.0 / 6, 1e-12);
    EXPECT_NEAR(e.interior.over2, 1.0 / 6, 1e-12);
    // Edge: 19 px, 57 channels, one error of 10: RMSE = sqrt(100 / 57) / 255 = 1.324532/255,
    //   PSNR = 20 log10(255 / 1.324532) = 45.68955 dB; max 10/255; over1 = over2 = 1/19.
    EXPECT_EQ(e.edge.pixels, 19u);
    EXPECT_NEAR(e.edge.maxAbs * 255, 10.0, 1e-9);
    EXPECT_NEAR(e.edge.rmse * 255, 1.3245324, 1e-6);
    EXPECT_NEAR(e.edge.psnrDb, 45.68955, 1e-4);
    EXPECT_NEAR(e.edge.over1, 1.0 / 19, 1e-12);
}

TEST(FrameError, ACreaseBetweenFacesAndAPartlyCoveredPixelAreNotInterior) {
    // 7x5, all covered; face 0 in columns 0..2, face 1 in columns 3..6; pixel (6, 0) only half covered.
    //   candidates x in 1..5, y in 1..3. One face in the 3x3: x = 1 (cols 0..2), x = 4 (3..5), x = 5 (4..6);
    //   x = 2 and x = 3 straddle the crease. (5, 1) sees (6, 0): not interior. -> 3 * 3 - 1 = 8 pixels.
    ReferenceFrame ref = flatReference(7, 5, 0.5);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x) cover(ref, x, y, x <= 2 ? 0 : 1);
    cover(ref, 6, 0, 1, 0.5);
    const Image frame = flatImage(7, 5, 128);  // 128/255 - 0.5 = 0.5/255 everywhere
    const FrameError e = compareWithReference(frame, ref, ref);
    EXPECT_EQ(e.interior.pixels, 8u);
    EXPECT_EQ(e.edge.pixels, 35u - 8u);
    // Every channel is 0.5/255 off: RMSE = max = 0.5/255, PSNR = 20 log10(510) = 54.1514 dB, none over 1/255.
    EXPECT_NEAR(e.interior.rmse * 255, 0.5, 1e-9);
    EXPECT_NEAR(e.interior.maxAbs * 255, 0.5, 1e-9);
    EXPECT_NEAR(e.interior.psnrDb, 54.15140, 1e-4);
    EXPECT_EQ(e.interior.over1, 0.0);
}

TEST(FrameError, ExactFrameHasInfinitePsnrAndReadsBottomUpRowsInImageOrder) {
    // A bottom-up frame (as glReadPixels leaves it) must be compared by picture row, not storage row.
    ReferenceFrame ref = flatReference(5, 5, 0.0);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 5; ++x) cover(ref, x, y, 0);
    ref.color[0] = glm::dvec3(1.0);  // the top-left pixel (row 0 is the top)
    Image frame = flatImage(5, 5, 0);
    frame.bottomUp = true;
    frame.at(0, 0)[0] = frame.at(0, 0)[1] = frame.at(0, 0)[2] = 255;  // also the top-left pixel
    const FrameError e = compareWithReference(frame, ref, ref);
    EXPECT_EQ(e.interior.pixels, 9u);  // the 3x3 inside a 5x5
    EXPECT_EQ(e.interior.rmse, 0.0);
    EXPECT_EQ(e.interior.psnrDb, std::numeric_limits<double>::infinity());
    EXPECT_EQ(e.edge.pixels, 16u);
    EXPECT_EQ(e.edge.maxAbs, 0.0);
}

TEST(FrameError, RefusesFramesOfDifferentSizes) {
    const ReferenceFrame ref = flatReference(4, 4, 0.0);
    EXPECT_THROW(compareWithReference(flatImage(4, 5, 0), ref, ref), std::invalid_argument);
}

}  // namespace
}  // namespace glserve
