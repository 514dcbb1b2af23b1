// Nearest-first triangle order: depths worked out by hand, ties, and the house from its front and its back.
#include <gtest/gtest.h>

#include <algorithm>

#include "model/camera.h"
#include "model/draw_order.h"
#include "model/paper_mesh.h"

namespace glserve {
namespace {

TEST(DrawOrder, NearestCentroidFirstUnderTheView) {
    // Identity view: eye-space z is the model's z; the eye looks down -Z, so z = -1 is nearest.
    const std::vector<glm::dvec3> centroids = {{0, 0, -5}, {0, 0, -1}, {0, 0, -3}};
    EXPECT_EQ(nearestFirst(centroids, glm::dmat4(1.0)), (std::vector<std::uint32_t>{1, 2, 0}));
    // Turned half round about Y (z -> -z) and pushed back by 10: eye z = -10 - z, so z = -5 -> -5 is nearest.
    glm::dmat4 turned(1.0);
    turned[0][0] = -1;
    turned[2][2] = -1;
    turned[3][2] = -10;
    EXPECT_EQ(nearestFirst(centroids, turned), (std::vector<std::uint32_t>{0, 2, 1}));
}

TEST(DrawOrder, EqualDepthsKeepTheMeshOrder) {
    const std::vector<glm::dvec3> centroids = {{1, 0, -2}, {0, 0, -4}, {-1, 0, -2}, {0, 5, -2}};
    EXPECT_EQ(nearestFirst(centroids, glm::dmat4(1.0)), (std::vector<std::uint32_t>{0, 2, 3, 1}));
}

TEST(DrawOrder, TheHousesFrontWallComesBeforeItsBackWall) {
    const Model& house = builtinHouse();
    const Primitive& p = house.primitives.at(0);
    const std::vector<glm::dvec3> centroids = triangleCentroids(p.positions, p.indices);
    ASSERT_EQ(centroids.size(), p.indices.size() / 3);
    std::size_t front = 0, back = 0;  // the triangles with the largest and smallest model z
    for (std::size_t t = 0; t < centroids.size(); ++t) {
        if (centroids[t].z > centroids[front].z) front = t;
        if (centroids[t].z < centroids[back].z) back = t;
    }
    const auto position = [](const std::vector<std::uint32_t>& order, std::size_t t) {
        return std::find(order.begin(), order.end(), t) - order.begin();
    };
    View fromFront;  // the default view: the eye on +Z
    const auto a = nearestFirst(centroids, cameraMatrices(fromFront, house.bounds, 1.0).modelView);
    EXPECT_LT(position(a, front), position(a, back));
    View fromBehind;
    fromBehind.orientation = fromYawPitchRoll({180, 0, 0});
    const auto b = nearestFirst(centroids, cameraMatrices(fromBehind, house.bounds, 1.0).modelView);
    EXPECT_LT(position(b, back), position(b, front));
}

}  // namespace
}  // namespace glserve
