// The PLY loader: ASCII and both binary byte orders read alike, the properties under their common
// names, colours scaled by their type, unknown elements and properties skipped by their declared
// sizes, counts checked against the file before anything is allocated, point clouds refused;
// then Debian's samples (assimp-testmodels).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>

#include "model/model.h"
#include "tests/support/loader_expect.h"

namespace glserve {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

Model parse(const Bytes& bytes) { return parsePly(bytes, "test.ply", {}); }

std::string refusal(const Bytes& bytes) {
    return test_support::refusalOf([&] { parse(bytes); });
}

// A quad (two triangles as one polygon) with colours and texture coordinates, an element the
// loader does not know before the faces, and a face property beside the indices.
const char* kHeader =
    "ply\nformat %s 1.0\ncomment a quad\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float u\nproperty float v\n"
    "element material 1\nproperty list uchar short codes\nproperty double weight\n"
    "element face 1\nproperty uchar flags\nproperty list uchar int vertex_indices\nend_header\n";

std::string header(const char* format) {
    char out[600];
    std::snprintf(out, sizeof out, kHeader, format);
    return out;
}

template <class T>
void put(Bytes& out, T value, bool big) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big) std::reverse(b, b + sizeof(T));
    out.insert(out.end(), b, b + sizeof(T));
}

Bytes binaryQuad(bool big) {
    Bytes out = text(header(big ? "binary_big_endian" : "binary_little_endian"));
    const float corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const std::uint8_t colours[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}};
    for (int i = 0; i < 4; ++i) {
        put(out, corners[i][0], big);
        put(out, corners[i][1], big);
        put(out, 0.0f, big);
        for (std::uint8_t c : colours[i]) out.push_back(c);
        put(out, corners[i][0], big);
        put(out, corners[i][1], big);
    }
    out.push_back(2);  // material: a list of two shorts, then a double
    put<std::int16_t>(out, 7, big);
    put<std::int16_t>(out, -7, big);
    put(out, 0.5, big);
    out.push_back(9);  // the face's flags
    out.push_back(4);
    for (std::int32_t i : {0, 1, 2, 3}) put(out, i, big);
    return out;
}

const std::string kAsciiQuad = header("ascii") +
                               "0 0 0 255 0 0 0 0\n1 0 0 0 255 0 1 0\n1 1 0 0 0 255 1 1\n0 1 0 255 255 255 0 1\n"
                               "2 7 -7 0.5\n9 4 0 1 2 3\n";

void expectTheQuad(const Model& m) {
    ASSERT_EQ(m.primitives.size(), 1u);
    const Primitive& p = m.primitives[0];
    EXPECT_EQ(p.positions.size(), 4u);
    EXPECT_EQ(p.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));  // the polygon as a fan
    ASSERT_EQ(p.colors.size(), 4u);
    EXPECT_EQ(p.colors[0], glm::vec3(1, 0, 0));
    EXPECT_EQ(p.colors[2], glm::vec3(0, 0, 1));
    ASSERT_EQ(p.texCoords.size(), 4u);
    EXPECT_EQ(p.texCoords[2], glm::vec2(1, 1));
    EXPECT_EQ(p.normals.size(), 4u);  // computed: the file has none
    EXPECT_NE(test_support::joined(m.warnings).find("1 polygon(s) of more than 3 corners drawn as fans"), std::string::npos) << test_support::joined(m.warnings);
}

TEST(PlyLoader, AsciiAndBothBinaryByteOrdersReadTheSameQuad) {
    const Model ascii = parse(text(kAsciiQuad)), little = parse(binaryQuad(false)), big = parse(binaryQuad(true));
    expectTheQuad(ascii);
    expectTheQuad(little);
    expectTheQuad(big);
    EXPECT_EQ(little.contentHash, ascii.contentHash);
    EXPECT_EQ(big.contentHash, ascii.contentHash);
}

TEST(PlyLoader, FloatColoursAreTakenAsTheyAre) {
    const Model m = parse(text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                               "property float red\nproperty float green\nproperty float blue\nelement face 1\n"
                               "property list uchar uint vertex_indices\nend_header\n"
                               "0 0 0 0.25 0.5 1\n1 0 0 0.25 0.5 1\n0 1 0 2 -1 0.5\n3 0 1 2\n"));
    EXPECT_EQ(m.primitives[0].colors[0], glm::vec3(0.25f, 0.5f, 1.0f));
    EXPECT_EQ(m.primitives[0].colors[2], glm::vec3(1.0f, 0.0f, 0.5f));  // clamped to [0, 1]
}

TEST(PlyLoader, EachMalformedFileIsRefusedWithOneLineNamingWhere) {
    EXPECT_NE(refusal(text("solid x\n")).find("not a PLY file"), std::string::npos);
    EXPECT_NE(refusal(text("ply\nformat ascii 2.0\nend_header\n")).find("header line 2: expected \"format ENCODING 1.0\""),
              std::string::npos);
    EXPECT_NE(refusal(text("ply\nformat ascii 1.0\nelement vertex 3\n")).find("ends inside the header"), std::string::npos);
    EXPECT_NE(refusal(text("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n")).find("unknown type \"quad\""),
              std::string::npos);
    // A count the data cannot hold is refused before anything is allocated for it.
    const std::string huge = refusal(text(
        "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0123456789"));
    EXPECT_NE(huge.find("claims 4000000000 records, more than the 10 bytes of data can hold"), std::string::npos) << huge;
    std::string truncated = kAsciiQuad;
    truncated.resize(truncated.size() - 4);
    EXPECT_NE(refusal(text(truncated)).find("ends in the middle of the data"), std::string::npos) << refusal(text(truncated));
    std::string outOfRange = kAsciiQuad;
    outOfRange.replace(outOfRange.rfind('3'), 1, "9");
    EXPECT_NE(refusal(text(outOfRange)).find("face 0: vertex index 9 is out of range (4 vertices)"), std::string::npos)
        << refusal(text(outOfRange));
    std::string notANumber = kAsciiQuad;
    notANumber.replace(notANumber.find("end_header\n0") + 11, 1, "x");
    EXPECT_NE(refusal(text(notANumber)).find("\"x\" is not a number"), std::string::npos) << refusal(text(notANumber));
    // An index past any integer is said as the file gave it (found by fuzz_ply: its cast was undefined).
    const std::string triangle = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                 "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 ";
    EXPECT_NE(refusal(text(triangle + "3" + std::string(62, '0') + "\n")).find("vertex index 3e+62 is out of range"),
              std::string::npos)
        << refusal(text(triangle + "3" + std::string(62, '0') + "\n"));
    std::string floatIndices = triangle + "2\n";
    floatIndices.replace(floatIndices.find("uchar int"), 9, "uchar float");
    EXPECT_NE(refusal(text(floatIndices)).find("vertex indices are not of an integer type"), std::string::npos) << refusal(text(floatIndices));
    EXPECT_NE(refusal(text("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                           "end_header\n0 0 0\n"))
                  .find("no faces: a point cloud of 1 vertices"),
              std::string::npos);
}

const std::string kPly = "/usr/share/assimp/models/PLY/";

std::string sample(const std::string& name) {
    if (!std::filesystem::exists(kPly + name))
        ADD_FAILURE() << kPly + name << " is missing: apt-get install assimp-testmodels (scripts/setup.sh does)";
    return kPly + name;
}

TEST(PlyLoader, DebiansSamplesLoadOrAreRefusedWithTheirReason) {
    EXPECT_EQ(loadModel(sample("cube.ply")).triangleCount(), 12u);         // six quads, vertex_index, float32/uint8/int32 names
    EXPECT_EQ(loadModel(sample("cube_binary.ply")).triangleCount(), 12u);  // binary little-endian
    const Model uv = loadModel(sample("cube_uv.ply"));
    EXPECT_EQ(uv.triangleCount(), 12u);
    EXPECT_EQ(uv.primitives[0].texCoords.size(), 24u);  // s, t
    const Model colour = loadModel(sample("float-color.ply"));
    ASSERT_EQ(colour.primitives[0].colors.size(), 3u);
    EXPECT_EQ(colour.primitives[0].colors[0], glm::vec3(0, 0, 1));  // float colours, alpha ignored
    const Model wuson = loadModel(sample("Wuson.ply"));  // Blender 2.4's banner line in the header: said, read as a comment
    EXPECT_EQ(wuson.triangleCount(), 3732u);
    EXPECT_NE(test_support::joined(wuson.warnings).find("no PLY keyword; read as a comment"), std::string::npos) << test_support::joined(wuson.warnings);
    for (const char* cloud : {"points.ply", "pond.0.ply"}) {
        try {
            loadModel(sample(cloud));
            ADD_FAILURE() << cloud << " loaded";
        } catch (const ModelError& e) {
            EXPECT_NE(std::string(e.what()).find("no faces: a point cloud"), std::string::npos) << e.what();
        }
    }
    try {
        loadModel(sample("issue623.ply"));
        ADD_FAILURE() << "issue623.ply loaded";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("declared on the vertex element"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace glserve
