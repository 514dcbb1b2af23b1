#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "model/mesh.h"

namespace glserve {
namespace {

std::string readFixture(const std::string& name) {
    std::ifstream in(std::string(GLSERVE_TEST_DATA_DIR) + "/" + name);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string expectMeshError(const std::string& json) {
    try {
        parseMesh(json);
    } catch (const MeshError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no MeshError for " << json;
    return "";
}

// A single valid triangle, counter-clockwise seen from +Z, with +Z normals.
constexpr const char* kTriangle = R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],
  "vertexNormals":[0,0,1, 0,0,1, 0,0,1], "vertexTextureCoords":[0,0, 1,0, 0,1], "indices":[0,1,2]})";

TEST(Mesh, BuiltinHouseIsThePapersHouseRebuilt) {
    const Mesh& house = builtinHouse();
    EXPECT_EQ(house.vertices.size(), 26u);
    EXPECT_EQ(house.indices.size(), 14u * 3);
    EXPECT_TRUE(house.warnings.empty()) << house.warnings.front();
    EXPECT_EQ(house.bounds.min, glm::dvec3(-1, -1, -2));
    EXPECT_EQ(house.bounds.max, glm::dvec3(1, 2, 2));
    for (const auto& v : house.vertices) EXPECT_NEAR(glm::length(v.normal), 1.0, 1e-12);
}

TEST(Mesh, EveryHouseNormalAgreesWithItsFaceWinding) {
    const Mesh& house = builtinHouse();
    for (std::size_t t = 0; t < house.indices.size() / 3; ++t) {
        const auto& a = house.vertices[house.indices[3 * t]];
        const auto& b = house.vertices[house.indices[3 * t + 1]];
        const auto& c = house.vertices[house.indices[3 * t + 2]];
        const glm::dvec3 face = glm::normalize(glm::cross(b.position - a.position, c.position - a.position));
        EXPECT_NEAR(glm::dot(face, a.normal), 1.0, 1e-12) << "triangle " << t;
    }
}

TEST(Mesh, RejectsThePapersPrintedDamagedArrays) {
    const std::string message = expectMeshError(readFixture("paper_house_damaged.json"));
    EXPECT_NE(message.find("vertexPositions has 76 numbers, not a multiple of 3"), std::string::npos) << message;
    EXPECT_NE(message.find("damaged"), std::string::npos) << message;
}

TEST(Mesh, AcceptsAValidTriangle) {
    const Mesh mesh = parseMesh(kTriangle);
    EXPECT_EQ(mesh.vertices.size(), 3u);
    EXPECT_TRUE(mesh.warnings.empty());
}

TEST(Mesh, TheContentHashFollowsTheGeometry) {
    const Mesh a = parseMesh(kTriangle);
    EXPECT_NE(a.contentHash, 0u);
    EXPECT_EQ(a.contentHash, parseMesh(kTriangle).contentHash);
    const Mesh moved = parseMesh(R"({"vertexPositions":[0,0,0, 1,0,0, 0,2,0],
      "vertexNormals":[0,0,1, 0,0,1, 0,0,1], "vertexTextureCoords":[0,0, 1,0, 0,1], "indices":[0,1,2]})");
    EXPECT_NE(moved.contentHash, a.contentHash);
    const Mesh retextured = parseMesh(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],
      "vertexNormals":[0,0,1, 0,0,1, 0,0,1], "vertexTextureCoords":[0,0, 1,0, 0,0.5], "indices":[0,1,2]})");
    EXPECT_NE(retextured.contentHash, a.contentHash);
    EXPECT_EQ(builtinHouse().contentHash, meshContentHash(builtinHouse()));
}

TEST(Mesh, NamesEachStructuralError) {
    EXPECT_NE(expectMeshError("[1,2]").find("must be a JSON object"), std::string::npos);
    EXPECT_NE(expectMeshError("{").find("not valid JSON"), std::string::npos);
    EXPECT_NE(expectMeshError(R"({"vertexNormals":[0,0,1],"vertexTextureCoords":[0,0],"indices":[0,0,0]})")
                  .find("missing field \"vertexPositions\""),
              std::string::npos);
    EXPECT_NE(expectMeshError(R"({"vertexPositions":"x","vertexNormals":[0,0,1],"vertexTextureCoords":[0,0],"indices":[0]})")
                  .find("\"vertexPositions\" must be an array"),
              std::string::npos);
    EXPECT_NE(expectMeshError(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],"vertexNormals":[0,0,1, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,2]})")
                  .find("vertexNormals describes 2 vertices but vertexPositions 3"),
              std::string::npos);
    EXPECT_NE(expectMeshError(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],"vertexNormals":[0,0,1, 0,0,1, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1, 1,1],"indices":[0,1,2]})")
                  .find("vertexTextureCoords describes 4 vertices"),
              std::string::npos);
    EXPECT_NE(expectMeshError(R"({"vertexPositions":[0,0,0, 1,0,0, 0,"a",0],"vertexNormals":[0,0,1, 0,0,1, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,2]})")
                  .find("vertexPositions[7] is not a number"),
              std::string::npos);
    EXPECT_NE(expectMeshError(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1e999,0],"vertexNormals":[0,0,1, 0,0,1, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,2]})")
                  .find("not valid JSON"),
              std::string::npos);
    EXPECT_NE(expectMeshError(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],"vertexNormals":[0,0,1, 0,0,1, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,3]})")
                  .find("indices[2] = 3 is out of range (3 vertices)"),
              std::string::npos);
    EXPECT_NE(expectMeshError(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],"vertexNormals":[0,0,1, 0,0,1, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1]})")
                  .find("indices has 2 entries, not a multiple of 3"),
              std::string::npos);
    EXPECT_NE(expectMeshError(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],"vertexNormals":[0,0,1, 0,0,1, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,1.5]})")
                  .find("indices[2] is not an integer"),
              std::string::npos);
    EXPECT_NE(expectMeshError(R"({"vertexPositions":[0,0,0, 1,0,0, 2,0,0],"vertexNormals":[0,0,1, 0,0,1, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,2]})")
                  .find("triangle 0 (vertices 0, 1, 2) is degenerate"),
              std::string::npos);
}

TEST(Mesh, RepairsAZeroNormalAndSaysSo) {
    const Mesh mesh = parseMesh(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],"vertexNormals":[0,0,1, 0,0,-0.0, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,2]})");
    EXPECT_EQ(mesh.vertices[1].normal, glm::dvec3(0, 0, 1));
    ASSERT_EQ(mesh.warnings.size(), 1u);
    EXPECT_NE(mesh.warnings[0].find("vertex 1 is zero"), std::string::npos) << mesh.warnings[0];
}

TEST(Mesh, ReportsANormalAgainstItsWinding) {
    const Mesh mesh = parseMesh(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],"vertexNormals":[0,0,1, 0,0,-0.7, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,2]})");
    ASSERT_EQ(mesh.warnings.size(), 1u);
    EXPECT_NE(mesh.warnings[0].find("normal of vertex 1 points against the face's winding"), std::string::npos);
}

TEST(Mesh, NonUnitNormalsAreFine) {
    const Mesh mesh = parseMesh(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],"vertexNormals":[0,0,0.7, 0,0,3, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,2]})");
    EXPECT_TRUE(mesh.warnings.empty());
}

}  // namespace
}  // namespace glserve
