#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "model/paper_mesh.h"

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
        parsePaperMesh(json, "test");
    } catch (const MeshError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no MeshError for " << json;
    return "";
}

// A single valid triangle, counter-clockwise seen from +Z, with +Z normals.
constexpr const char* kTriangle = R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],
  "vertexNormals":[0,0,1, 0,0,1, 0,0,1], "vertexTextureCoords":[0,0, 1,0, 0,1], "indices":[0,1,2]})";

Model parseMesh(const std::string& json) { return parsePaperMesh(json, "test"); }

TEST(Mesh, BuiltinHouseIsThePapersHouseRebuilt) {
    const Model& house = builtinHouse();
    ASSERT_EQ(house.primitives.size(), 1u);
    const Primitive& p = house.primitives[0];
    EXPECT_EQ(p.positions.size(), 26u);
    EXPECT_EQ(p.indices.size(), 14u * 3);
    EXPECT_EQ(p.texCoords.size(), 26u);
    EXPECT_TRUE(house.warnings.empty()) << house.warnings.front();
    EXPECT_EQ(house.bounds.min, glm::dvec3(-1, -1, -2));
    EXPECT_EQ(house.bounds.max, glm::dvec3(1, 2, 2));
    for (const auto& n : p.normals) EXPECT_NEAR(glm::length(glm::dvec3(n)), 1.0, 1e-7);
}

TEST(Mesh, TheHouseIsOneDoubleSidedBrickPrimitiveViewedFromThePapersDistance) {
    const Model& house = builtinHouse();
    ASSERT_EQ(house.materials.size(), 1u);
    const PhongMaterial& m = house.materials[0];
    const Material paper;  // the request's default coefficients are the paper's
    EXPECT_EQ(m.ambient, paper.ambient);
    EXPECT_EQ(m.diffuse, paper.diffuse);
    EXPECT_EQ(m.specular, paper.specular);
    EXPECT_EQ(m.shininess, paper.shininess);
    EXPECT_EQ(m.baseTexture, -1);
    EXPECT_EQ(m.builtinTexture, TextureName::Brick);
    EXPECT_TRUE(m.doubleSided);
    EXPECT_FALSE(house.primitives[0].closedOutward);  // open at the bottom: its inside shows
    EXPECT_FALSE(house.framed);                       // the paper's distance 8, not framed
    EXPECT_TRUE(house.autoGpaa);
    EXPECT_TRUE(house.surface.empty());               // the bounding sphere stops the eye
    EXPECT_TRUE(house.primitives[0].lods.empty());
    ASSERT_TRUE(house.primitives[0].edges);
    EXPECT_GT(house.primitives[0].edges->edgeCount(), 0u);
}

TEST(Mesh, EveryHouseNormalAgreesWithItsFaceWinding) {
    const Primitive& house = builtinHouse().primitives[0];
    for (std::size_t t = 0; t < house.indices.size() / 3; ++t) {
        const glm::dvec3 a(house.positions[house.indices[3 * t]]);
        const glm::dvec3 b(house.positions[house.indices[3 * t + 1]]);
        const glm::dvec3 c(house.positions[house.indices[3 * t + 2]]);
        const glm::dvec3 face = glm::normalize(glm::cross(b - a, c - a));
        EXPECT_NEAR(glm::dot(face, glm::dvec3(house.normals[house.indices[3 * t]])), 1.0, 1e-7) << "triangle " << t;
    }
}

TEST(Mesh, RejectsThePapersPrintedDamagedArrays) {
    const std::string message = expectMeshError(readFixture("paper_house_damaged.json"));
    EXPECT_NE(message.find("vertexPositions has 76 numbers, not a multiple of 3"), std::string::npos) << message;
    EXPECT_NE(message.find("damaged"), std::string::npos) << message;
}

TEST(Mesh, AcceptsAValidTriangle) {
    const Model mesh = parseMesh(kTriangle);
    EXPECT_EQ(mesh.primitives.at(0).positions.size(), 3u);
    EXPECT_TRUE(mesh.warnings.empty());
}

TEST(Mesh, TheContentHashFollowsTheGeometry) {
    const Model a = parseMesh(kTriangle);
    EXPECT_NE(a.contentHash, 0u);
    EXPECT_EQ(a.contentHash, parseMesh(kTriangle).contentHash);
    const Model moved = parseMesh(R"({"vertexPositions":[0,0,0, 1,0,0, 0,2,0],
      "vertexNormals":[0,0,1, 0,0,1, 0,0,1], "vertexTextureCoords":[0,0, 1,0, 0,1], "indices":[0,1,2]})");
    EXPECT_NE(moved.contentHash, a.contentHash);
    const Model retextured = parseMesh(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],
      "vertexNormals":[0,0,1, 0,0,1, 0,0,1], "vertexTextureCoords":[0,0, 1,0, 0,0.5], "indices":[0,1,2]})");
    EXPECT_NE(retextured.contentHash, a.contentHash);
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
    const Model mesh = parseMesh(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],"vertexNormals":[0,0,1, 0,0,-0.0, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,2]})");
    EXPECT_EQ(mesh.primitives[0].normals[1], glm::vec3(0, 0, 1));
    ASSERT_EQ(mesh.warnings.size(), 1u);
    EXPECT_NE(mesh.warnings[0].find("vertex 1 is zero"), std::string::npos) << mesh.warnings[0];
}

TEST(Mesh, ReportsANormalAgainstItsWinding) {
    const Model mesh = parseMesh(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],"vertexNormals":[0,0,1, 0,0,-0.7, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,2]})");
    ASSERT_EQ(mesh.warnings.size(), 2u);  // and that it was not of unit length
    EXPECT_NE(mesh.warnings[0].find("normal of vertex 1 points against the face's winding"), std::string::npos);
}

TEST(Mesh, NonUnitNormalsAreNormalizedAndSaidOnce) {
    const Model mesh = parseMesh(R"({"vertexPositions":[0,0,0, 1,0,0, 0,1,0],"vertexNormals":[0,0,0.7, 0,0,3, 0,0,1],
        "vertexTextureCoords":[0,0, 1,0, 0,1],"indices":[0,1,2]})");
    ASSERT_EQ(mesh.warnings.size(), 1u);
    EXPECT_NE(mesh.warnings[0].find("2 normal(s) not of unit length; normalized"), std::string::npos) << mesh.warnings[0];
    for (const glm::vec3& n : mesh.primitives[0].normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
}

TEST(Mesh, AFileIsReadWithinTheFileLimit) {
    ModelLimits limits;
    limits.maxFileBytes = 100;
    try {
        loadPaperMesh(std::string(GLSERVE_TEST_DATA_DIR) + "/paper_house_damaged.json", limits);
        ADD_FAILURE() << "no MeshError";
    } catch (const MeshError& e) {
        EXPECT_NE(std::string(e.what()).find("100"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace glserve
