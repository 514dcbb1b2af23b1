// Whether back faces can show (model/closed_surface.h): closed, consistently wound, and which way round.
#include <gtest/gtest.h>

#include <filesystem>

#include "model/closed_surface.h"
#include "model/model.h"
#include "testing/shape_gen.h"

namespace glserve {
namespace {

const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";

TEST(ClosedSurface, WatertightAndConsistentlyWoundOnly) {
    Primitive p = subdividedSphere(3);
    EXPECT_TRUE(isClosedSurface(p.positions, p.indices));
    Primitive flipped = p;
    std::swap(flipped.indices[4], flipped.indices[5]);  // one triangle wound the other way
    EXPECT_FALSE(isClosedSurface(flipped.positions, flipped.indices));
    Primitive holed = p;
    holed.indices.resize(holed.indices.size() - 3);  // one triangle missing
    EXPECT_FALSE(isClosedSurface(holed.positions, holed.indices));
    Primitive doubled = p;  // a surface given twice: each edge met twice each way
    doubled.indices.insert(doubled.indices.end(), p.indices.begin(), p.indices.end());
    EXPECT_FALSE(isClosedSurface(doubled.positions, doubled.indices));
    // A seam: the same position as two vertices still closes.
    Primitive seamed = p;
    seamed.positions.push_back(seamed.positions[seamed.indices[0]]);
    seamed.normals.push_back(seamed.normals[seamed.indices[0]]);
    seamed.indices[0] = static_cast<std::uint32_t>(seamed.positions.size() - 1);
    EXPECT_TRUE(isClosedSurface(seamed.positions, seamed.indices));
    if (std::filesystem::exists(kBunny)) {
        EXPECT_TRUE(loadModel(kBunny).primitives[0].closedOutward) << "the bunny is watertight and wound outward";
    }
}

// The 2 x 2 x 2 cube as 12 triangles, counter-clockwise seen from outside, moved by `offset`.
Primitive cube(glm::vec3 offset) {
    Primitive p;
    for (int i = 0; i < 8; ++i) p.positions.push_back(offset + glm::vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
    p.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    return p;
}

Primitive reversed(Primitive p) {
    for (std::size_t t = 0; t < p.indices.size(); t += 3) std::swap(p.indices[t + 1], p.indices[t + 2]);
    return p;
}

TEST(ClosedSurface, TheSignedVolumeSaysWhichWayTheFacesPoint) {
    const Primitive out = cube({0, 0, 0});
    ASSERT_TRUE(isClosedSurface(out.positions, out.indices));
    EXPECT_DOUBLE_EQ(signedVolume(out.positions, out.indices), 8.0);
    const Primitive in = reversed(out);
    EXPECT_TRUE(isClosedSurface(in.positions, in.indices)) << "closed either way round";
    EXPECT_DOUBLE_EQ(signedVolume(in.positions, in.indices), -8.0);
    EXPECT_TRUE(isClosedOutward(out.positions, out.indices));
    EXPECT_FALSE(isClosedOutward(in.positions, in.indices)) << "an inward cube shows its back faces from outside";
    // Far from the origin the sum stays exact: it is taken about the box's centre.
    const Primitive far = cube({1e6f, -3e6f, 2e6f});
    EXPECT_NEAR(signedVolume(far.positions, far.indices), 8.0, 1e-6);
    const Primitive sphere = subdividedSphere(3);
    EXPECT_TRUE(isClosedOutward(sphere.positions, sphere.indices));
}

TEST(ClosedSurface, EachPartMustBeWoundOutward) {
    // A large cube wound outward and a small one apart from it wound inward: the sum is positive,
    // but the small one's back faces show from outside.
    Primitive both = cube({0, 0, 0});
    for (auto& p : both.positions) p *= 3.0f;
    const Primitive small = reversed(cube({10, 0, 0}));
    const auto base = static_cast<std::uint32_t>(both.positions.size());
    both.positions.insert(both.positions.end(), small.positions.begin(), small.positions.end());
    for (std::uint32_t i : small.indices) both.indices.push_back(base + i);
    ASSERT_TRUE(isClosedSurface(both.positions, both.indices));
    ASSERT_GT(signedVolume(both.positions, both.indices), 0.0);
    EXPECT_FALSE(isClosedOutward(both.positions, both.indices));
    Primitive twoOut = cube({0, 0, 0});
    const Primitive other = cube({10, 0, 0});
    for (std::uint32_t i : other.indices) twoOut.indices.push_back(8 + i);
    twoOut.positions.insert(twoOut.positions.end(), other.positions.begin(), other.positions.end());
    EXPECT_TRUE(isClosedOutward(twoOut.positions, twoOut.indices));
}

}  // namespace
}  // namespace glserve
