// The STL loader: binary told from ASCII by size, several solids as one model, the weld by exact
// position, normals split at the crease angle, facet normals checked against the winding, and
// each malformed file refused with one line; then Debian's samples (assimp-testmodels).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <set>
#include <string>

#include "model/closed_surface.h"
#include "model/model.h"
#include "tests/support/loader_expect.h"

namespace glserve {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

void putFloat(Bytes& out, float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int k = 0; k < 4; ++k) out.push_back(std::uint8_t(bits >> (8 * k)));
}

using Triangle = std::array<glm::vec3, 3>;

// A binary STL of these triangles (facet normals zero), its header starting with `header`.
Bytes binary(const std::vector<Triangle>& triangles, const std::string& header = "binary") {
    Bytes out(80, ' ');
    std::copy(header.begin(), header.end(), out.begin());
    const auto count = static_cast<std::uint32_t>(triangles.size());
    for (int k = 0; k < 4; ++k) out.push_back(std::uint8_t(count >> (8 * k)));
    for (const Triangle& t : triangles) {
        for (int k = 0; k < 3; ++k) putFloat(out, 0.0f);
        for (const glm::vec3& c : t)
            for (int k = 0; k < 3; ++k) putFloat(out, c[k]);
        out.push_back(0);
        out.push_back(0);
    }
    return out;
}

// The unit cube's 12 triangles, wound outward.
std::vector<Triangle> cube() {
    std::vector<Triangle> out;
    const auto quad = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
        out.push_back({a, b, c});
        out.push_back({a, c, d});
    };
    quad({0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1});  // +z
    quad({1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {1, 1, 0});  // -z
    quad({1, 0, 1}, {1, 0, 0}, {1, 1, 0}, {1, 1, 1});  // +x
    quad({0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0});  // -x
    quad({0, 1, 1}, {1, 1, 1}, {1, 1, 0}, {0, 1, 0});  // +y
    quad({0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1});  // -y
    return out;
}

Model parse(const Bytes& bytes, ModelLoadOptions options = {}) { return parseStl(bytes, "test.stl", options); }

std::string refusal(const Bytes& bytes, ModelLoadOptions options = {}) {
    return test_support::refusalOf([&] { parse(bytes, options); });
}

TEST(StlLoader, ABinaryFileIsKnownByItsSizeEvenWhenItsHeaderSaysSolid) {
    const Model m = parse(binary(cube(), "solid exported by a CAD program"));
    EXPECT_EQ(m.triangleCount(), 12u);
    EXPECT_NE(test_support::joined(m.info).find("binary STL"), std::string::npos) << test_support::joined(m.info);
}

TEST(StlLoader, TheCubeWeldsIntoEightPointsAndKeepsItsEdgesSharp) {
    const Model m = parse(binary(cube()));
    ASSERT_EQ(m.primitives.size(), 1u);
    const Primitive& p = m.primitives[0];
    EXPECT_NE(test_support::joined(m.info).find("36 corners welded into 8 points"), std::string::npos) << test_support::joined(m.info);
    // Every edge of the cube is 90 degrees, past the 30-degree crease: each face has its own four vertices.
    EXPECT_EQ(p.positions.size(), 24u);
    for (std::size_t t = 0; t < p.indices.size(); t += 3) {
        const glm::vec3 a = p.positions[p.indices[t]], b = p.positions[p.indices[t + 1]], c = p.positions[p.indices[t + 2]];
        const glm::vec3 face = glm::normalize(glm::cross(b - a, c - a));
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(glm::dot(p.normals[p.indices[t + std::size_t(k)]], face), 1.0f, 1e-6f) << t;
    }
    EXPECT_TRUE(isClosedOutward(p.positions, p.indices));  // split vertices, one closed surface
    // With a crease past 90 degrees the cube is one smooth surface over its 8 points.
    ModelLoadOptions smooth;
    smooth.creaseDegrees = 91;
    EXPECT_EQ(parse(binary(cube()), smooth).primitives[0].positions.size(), 8u);
}

TEST(StlLoader, FacesMeetingWithinTheCreaseShareTheirVerticesAndAMeanNormal) {
    // Two triangles folded 10 degrees along the x axis: one smooth surface of four vertices.
    const float s = std::sin(glm::radians(10.0f)), c = std::cos(glm::radians(10.0f));
    const Model m = parse(binary({{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, {{{1, 0, 0}, {0, 0, 0}, {0, -c, s}}}}));
    const Primitive& p = m.primitives[0];
    EXPECT_EQ(p.positions.size(), 4u);
    // The shared edge's vertices take both faces' normals: between +z and the folded face's.
    for (std::size_t v = 0; v < p.positions.size(); ++v)
        if (p.positions[v].y == 0.0f) {
            EXPECT_GT(p.normals[v].z, 0.99f) << v;
        }
}

TEST(StlLoader, SeveralAsciiSolidsAreOneModel) {
    const Model m = parse(text("solid first\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
                               "  endloop\n endfacet\nendsolid first\n"
                               "solid second\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 1\n   vertex 1 0 1\n   vertex 0 1 1\n"
                               "  endloop\n endfacet\nendsolid second\n"));
    EXPECT_EQ(m.triangleCount(), 2u);
    EXPECT_NE(test_support::joined(m.info).find("ASCII STL"), std::string::npos);
    EXPECT_TRUE(m.warnings.empty()) << test_support::joined(m.warnings);
}

TEST(StlLoader, AFacetNormalAgainstTheWindingIsSaidAndTheWindingWins) {
    const Model m = parse(text("solid s\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                               "endloop\nendfacet\nendsolid s\n"));
    EXPECT_NE(test_support::joined(m.warnings).find("1 facet normal(s) point against their triangle's winding"), std::string::npos)
        << test_support::joined(m.warnings);
    EXPECT_GT(m.primitives[0].normals[0].z, 0.99f);  // counter-clockwise from +z: the front faces +z
}

TEST(StlLoader, ZeroAreaTrianglesAreDroppedAndSaid) {
    const Model m = parse(binary({{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, {{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}}}));
    EXPECT_EQ(m.triangleCount(), 1u);
    EXPECT_NE(test_support::joined(m.warnings).find("1 triangle(s) of zero area dropped"), std::string::npos) << test_support::joined(m.warnings);
}

TEST(StlLoader, EachMalformedFileIsRefusedWithOneLine) {
    Bytes truncated = binary(cube());
    truncated.pop_back();
    const std::string sizes = refusal(truncated);
    EXPECT_NE(sizes.find("header counts 12 triangles, which would be 684 bytes, not 683"), std::string::npos) << sizes;
    EXPECT_NE(refusal(text("hello")).find("fewer than a binary header's 84"), std::string::npos);
    EXPECT_NE(refusal(text("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0")).find("line 4: \"\" is not a finite number"),
              std::string::npos)
        << refusal(text("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0"));
    EXPECT_NE(refusal(text("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n")).find("line 5: expected \"vertex\", found \"\""),
              std::string::npos);
    EXPECT_NE(refusal(text("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\n")).find("\"nan\" is not a finite number"),
              std::string::npos);
    EXPECT_NE(refusal(text("solid s\n")).find("line 2: the file ends inside a solid"), std::string::npos) << refusal(text("solid s\n"));
    EXPECT_NE(refusal(text("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\n"))
                  .find("line 7: expected \"endloop\", found \"vertex\""),
              std::string::npos);
    EXPECT_NE(refusal(text("solid s\nendsolid s\n")).find("no triangle with an area"), std::string::npos);
    EXPECT_NE(refusal(binary({{{{0, 0, 0}, {1e31f, 0, 0}, {0, 1, 0}}}})).find("not a finite number within 1e30"), std::string::npos);
}

TEST(StlLoader, ACountPastTheLimitIsRefusedBeforeItIsRead) {
    // A header that claims 4,000,001 triangles over a file that holds them all in size would take
    // 200 MB; the limit refuses it from the count.
    ModelLoadOptions options;
    options.limits.maxTriangles = 5;
    const std::string reason = refusal(binary(cube()), options);
    EXPECT_NE(reason.find("12 triangles, over the limit of 5"), std::string::npos) << reason;
    Bytes ascii = text("solid s\n");
    for (int i = 0; i < 6; ++i) {
        const std::string facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 " + std::to_string(i) + "\nvertex 1 0 " + std::to_string(i) +
                                  "\nvertex 0 1 " + std::to_string(i) + "\nendloop\nendfacet\n";
        ascii.insert(ascii.end(), facet.begin(), facet.end());
    }
    EXPECT_NE(refusal(ascii, options).find("more than 5 triangles"), std::string::npos) << refusal(ascii, options);
}

// Debian's samples: what each holds, and the binary and ASCII spiders alike.
const std::string kStl = "/usr/share/assimp/models/STL/";

Model sample(const std::string& name) {
    if (!std::filesystem::exists(kStl + name))
        ADD_FAILURE() << kStl + name << " is missing: apt-get install assimp-testmodels (scripts/setup.sh does)";
    return loadModel(kStl + name);
}

TEST(StlLoader, DebiansSamplesLoad) {
    // 1,368 facets, 56 of them of zero area; every facet normal points against its winding (the
    // spider is wound clockwise): said, and the winding decides (the material is two-sided anyway).
    const Model binarySpider = sample("Spider_binary.stl"), asciiSpider = sample("Spider_ascii.stl");
    EXPECT_EQ(binarySpider.triangleCount(), 1312u);
    EXPECT_NE(test_support::joined(binarySpider.warnings).find("56 triangle(s) of zero area dropped"), std::string::npos);
    EXPECT_NE(test_support::joined(binarySpider.warnings).find("1312 facet normal(s) point against"), std::string::npos);
    EXPECT_EQ(asciiSpider.triangleCount(), binarySpider.triangleCount());
    EXPECT_EQ(asciiSpider.vertexCount(), binarySpider.vertexCount());
    for (int k = 0; k < 3; ++k) {  // the same numbers, as printed decimals and as floats
        EXPECT_NEAR(asciiSpider.bounds.min[k], binarySpider.bounds.min[k], 1e-5);
        EXPECT_NEAR(asciiSpider.bounds.max[k], binarySpider.bounds.max[k], 1e-5);
    }
    const Model max = sample("3DSMaxExport.STL");  // binary, its header begins with "solid"
    EXPECT_NE(test_support::joined(max.info).find("binary STL"), std::string::npos) << test_support::joined(max.info);
    EXPECT_EQ(max.triangleCount(), 2000u);
    EXPECT_EQ(sample("triangle_with_two_solids.stl").triangleCount(), 2u);
    EXPECT_EQ(sample("triangle_with_empty_solid.stl").triangleCount(), 1u);
    EXPECT_EQ(sample("triangle.stl").triangleCount(), 1u);
    for (const char* name : {"Wuson.stl", "sphereWithHole.stl"}) {
        const Model m = sample(name);
        EXPECT_GT(m.triangleCount(), 200u) << name;
        // Welded: far fewer vertices than three a triangle, so shading, LOD and collision see one surface.
        EXPECT_LT(m.vertexCount(), m.triangleCount() * 3 / 2) << name;
    }
}

}  // namespace
}  // namespace glserve
