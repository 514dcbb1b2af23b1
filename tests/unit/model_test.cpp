// The glTF and OBJ loaders on small files written by the tests: rules, repairs, refusals, limits.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include "codec/image_decode.h"
#include "codec/png_codec.h"
#include "model/model.h"

namespace glserve {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A fresh folder under the system's temp directory, removed at the end of the test.
struct TempDir {
    fs::path path;
    TempDir() {
        std::random_device rd;
        path = fs::temp_directory_path() / ("glserve-model-test-" + std::to_string(rd()) + std::to_string(rd()));
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string write(const std::string& name, std::string_view bytes) const {
        const fs::path file = path / name;
        fs::create_directories(file.parent_path());
        std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        return file.string();
    }
};

std::string base64(std::string_view in) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const unsigned v = static_cast<unsigned char>(in[i]) << 16 | static_cast<unsigned char>(in[i + 1]) << 8 |
                           static_cast<unsigned char>(in[i + 2]);
        for (int s : {18, 12, 6, 0}) out += k[(v >> s) & 63];
    }
    if (i + 1 == in.size()) {
        const unsigned v = static_cast<unsigned char>(in[i]) << 16;
        out += {k[(v >> 18) & 63], k[(v >> 12) & 63], '=', '='};
    } else if (i + 2 == in.size()) {
        const unsigned v = static_cast<unsigned char>(in[i]) << 16 | static_cast<unsigned char>(in[i + 1]) << 8;
        out += {k[(v >> 18) & 63], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
    }
    return out;
}

// Builds a glTF document with one buffer: accessors over float or uint32 arrays.
struct Gltf {
    json doc = {{"asset", {{"version", "2.0"}}}, {"accessors", json::array()}, {"bufferViews", json::array()}};
    std::string bin;

    int view(std::string_view bytes) {
        while (bin.size() % 4) bin += '\0';
        doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}});
        bin += bytes;
        return static_cast<int>(doc["bufferViews"].size() - 1);
    }
    int floats(const std::vector<float>& v, const char* type) {
        const int bv = view({reinterpret_cast<const char*>(v.data()), v.size() * 4});
        const int comps = std::string(type) == "VEC3" ? 3 : std::string(type) == "VEC2" ? 2 : 1;
        doc["accessors"].push_back({{"bufferView", bv}, {"componentType", 5126}, {"count", v.size() / comps}, {"type", type}});
        return static_cast<int>(doc["accessors"].size() - 1);
    }
    int indices(const std::vector<std::uint32_t>& v) {
        const int bv = view({reinterpret_cast<const char*>(v.data()), v.size() * 4});
        doc["accessors"].push_back({{"bufferView", bv}, {"componentType", 5125}, {"count", v.size()}, {"type", "SCALAR"}});
        return static_cast<int>(doc["accessors"].size() - 1);
    }
    // One triangle mesh (mesh 0) from the given attributes, drawn by node 0, the scene's root.
    void triangleScene(const std::vector<float>& positions, const std::vector<float>& normals = {}) {
        json attributes = {{"POSITION", floats(positions, "VEC3")}};
        if (!normals.empty()) attributes["NORMAL"] = floats(normals, "VEC3");
        doc["meshes"] = {{{"primitives", {{{"attributes", attributes}}}}}};
        doc["nodes"] = {{{"mesh", 0}}};
        doc["scenes"] = {{{"nodes", {0}}}};
        doc["scene"] = 0;
    }
    std::string text(const std::string& bufferUri = "") {
        doc["buffers"] = {{{"byteLength", bin.size()},
                           {"uri", bufferUri.empty() ? "data:application/octet-stream;base64," + base64(bin) : bufferUri}}};
        return doc.dump();
    }
};

ModelLoadOptions withCodecs() {
    ModelLoadOptions o;
    o.decodeImage = textureImageDecoder();
    return o;
}

std::string loadError(const std::string& path, const ModelLoadOptions& options = withCodecs()) {
    try {
        loadModel(path, options);
    } catch (const ModelError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no ModelError for " << path;
    return "";
}

std::string parseObjError(const std::string& text, const std::string& folder = "") {
    try {
        parseObj(text, folder, "test.obj", withCodecs());
    } catch (const ModelError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no ModelError for " << text;
    return "";
}

bool hasWarning(const Model& m, std::string_view part) {
    for (const auto& w : m.warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

const std::vector<float> kTriangle = {0, 0, 0, 1, 0, 0, 0, 1, 0};

// ---------------------------------------------------------------- glTF

TEST(GltfLoader, LoadsATriangleFromADataUri) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle, {0, 0, 1, 0, 0, 1, 0, 0, 1});
    const Model m = loadModel(dir.write("t.gltf", g.text()), withCodecs());
    ASSERT_EQ(m.primitives.size(), 1u);
    EXPECT_EQ(m.triangleCount(), 1u);
    EXPECT_EQ(m.primitives[0].indices, (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_TRUE(m.primitives[0].texCoords.empty());
    ASSERT_EQ(m.materials.size(), 1u);  // none in the file: glTF's default, white without a highlight
    EXPECT_EQ(m.materials[0].diffuse, glm::dvec3(1.0));
    EXPECT_EQ(m.materials[0].specular, glm::dvec3(0.0));
    EXPECT_EQ(m.bounds.min, glm::dvec3(0, 0, 0));
    EXPECT_EQ(m.bounds.max, glm::dvec3(1, 1, 0));
    EXPECT_NE(m.contentHash, 0u);
}

TEST(GltfLoader, FlattensNodeTransformsWithNormalsThroughTheInverseTranspose) {
    TempDir dir;
    Gltf g;
    // A triangle in the plane x + y = 1 (normal (1,1,0)/sqrt2), under a parent
    // that scales x by 2 and a child that translates by (0, 0, 5).
    g.triangleScene({1, 0, 0, 0, 1, 0, 1, 0, 1}, {0.7071068f, 0.7071068f, 0, 0.7071068f, 0.7071068f, 0, 0.7071068f, 0.7071068f, 0});
    g.doc["nodes"] = {{{"children", {1}}, {"scale", {2, 1, 1}}}, {{"mesh", 0}, {"translation", {0, 0, 5}}}};
    const Model m = loadModel(dir.write("t.gltf", g.text()), withCodecs());
    const Primitive& p = m.primitives.at(0);
    EXPECT_EQ(p.positions[0], glm::vec3(2, 0, 5));
    EXPECT_EQ(p.positions[1], glm::vec3(0, 1, 5));
    // Scaled geometry: the plane is now x/2 + y = 1, normal (0.5, 1, 0) normalized, not (2, 1, 0).
    const glm::vec3 expected = glm::normalize(glm::vec3(0.5f, 1, 0));
    EXPECT_NEAR(glm::length(p.normals[0] - expected), 0.0f, 1e-6f);
    // The normal still agrees with the triangle's winding.
    const glm::vec3 face = glm::cross(p.positions[p.indices[1]] - p.positions[p.indices[0]],
                                      p.positions[p.indices[2]] - p.positions[p.indices[0]]);
    EXPECT_GT(glm::dot(face, p.normals[0]), 0.0f);
}

TEST(GltfLoader, AMirroringTransformKeepsFacesCounterClockwise) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle, {0, 0, 1, 0, 0, 1, 0, 0, 1});
    g.doc["nodes"][0]["scale"] = {-1, 1, 1};
    const Model m = loadModel(dir.write("t.gltf", g.text()), withCodecs());
    const Primitive& p = m.primitives.at(0);
    EXPECT_EQ(p.indices, (std::vector<std::uint32_t>{0, 2, 1}));
    const glm::vec3 face = glm::cross(p.positions[p.indices[1]] - p.positions[p.indices[0]],
                                      p.positions[p.indices[2]] - p.positions[p.indices[0]]);
    EXPECT_GT(glm::dot(face, p.normals[0]), 0.0f);
}

TEST(GltfLoader, InstancesAMeshOncePerNode) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["nodes"] = {{{"children", {1, 2}}}, {{"mesh", 0}}, {{"mesh", 0}, {"translation", {3, 0, 0}}}};
    const Model m = loadModel(dir.write("t.gltf", g.text()), withCodecs());
    EXPECT_EQ(m.triangleCount(), 2u);
    EXPECT_EQ(m.primitives.size(), 1u) << "two instances of one material: one primitive";
    EXPECT_EQ(m.bounds.max.x, 4.0);
}

TEST(GltfLoader, ComputesMissingNormalsAreaWeighted) {
    TempDir dir;
    // Two triangles share vertex 0: a big one in z = 0 (area 2) and a small
    // one in x = 0 (area 0.5): vertex 0's normal leans 4:1 toward +z.
    Gltf h;
    h.triangleScene({0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 1, 0, 0, 0, 1});
    h.doc["meshes"][0]["primitives"][0]["indices"] = h.indices({0, 1, 2, 0, 3, 4});
    const Model m = loadModel(dir.write("t.gltf", h.text()), withCodecs());
    const Primitive& p = m.primitives.at(0);
    EXPECT_NEAR(glm::length(p.normals[0] - glm::normalize(glm::vec3(1, 0, 4))), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::length(p.normals[1] - glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
    EXPECT_NEAR(glm::length(p.normals[3] - glm::vec3(1, 0, 0)), 0.0f, 1e-6f);
    EXPECT_TRUE(hasWarning(m, "without normals; computed area-weighted"));
}

TEST(GltfLoader, RepairsZeroAndNonFiniteNormalsAndSaysSo) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle, {0, 0, 0, 0, 0, 2, NAN, 0, 0});
    const Model m = loadModel(dir.write("t.gltf", g.text()), withCodecs());
    for (const auto& n : m.primitives[0].normals) EXPECT_NEAR(glm::length(n - glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
    EXPECT_TRUE(hasWarning(m, "2 normal(s) zero or not finite"));
    EXPECT_TRUE(hasWarning(m, "1 normal(s) not of unit length"));
}

TEST(GltfLoader, MapsMetallicRoughnessOntoPhongByTheDocumentedRule) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["materials"] = {
        {{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 1, 1}}, {"metallicFactor", 0}, {"roughnessFactor", 0.5}}}},
        {{"pbrMetallicRoughness", json::object()}, {"doubleSided", true}}};  // defaults: metallic 1, roughness 1
    g.doc["meshes"][0]["primitives"].push_back(g.doc["meshes"][0]["primitives"][0]);
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    g.doc["meshes"][0]["primitives"][1]["material"] = 1;
    const Model m = loadModel(dir.write("t.gltf", g.text()), withCodecs());
    ASSERT_EQ(m.materials.size(), 2u);
    const PhongMaterial& a = m.materials[0];
    EXPECT_EQ(a.diffuse, glm::dvec3(0.5, 0.25, 1));
    EXPECT_EQ(a.ambient, a.diffuse);
    EXPECT_DOUBLE_EQ(a.specular.x, 0.25);   // (1 - 0.5) * mix(0.5, 1, 0)
    EXPECT_DOUBLE_EQ(a.shininess, 7.5);     // (2 / 0.5^4 - 2) / 4
    EXPECT_FALSE(a.doubleSided);
    const PhongMaterial& b = m.materials[1];
    EXPECT_EQ(b.specular, glm::dvec3(0.0));  // roughness 1: no highlight
    EXPECT_DOUBLE_EQ(b.shininess, 0.0);
    EXPECT_TRUE(b.doubleSided);
}

TEST(GltfLoader, DecodesABaseColorTextureWithTheTopRowAtTOne) {
    TempDir dir;
    Image picture(2, 2);  // top row red, bottom row blue
    for (int x = 0; x < 2; ++x) {
        std::uint8_t* top = picture.at(x, 0);
        std::uint8_t* bottom = picture.at(x, 1);
        top[0] = 255, top[1] = 0, top[2] = 0, top[3] = 255;
        bottom[0] = 0, bottom[1] = 0, bottom[2] = 255, bottom[3] = 255;
    }
    dir.write("tex.png", encodePng(picture));
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = g.floats({0, 0, 1, 0, 0, 1}, "VEC2");
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    g.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    g.doc["textures"] = {{{"source", 0}}};
    g.doc["images"] = {{{"uri", "tex.png"}}};
    const Model m = loadModel(dir.write("t.gltf", g.text()), withCodecs());
    ASSERT_EQ(m.textures.size(), 1u);
    EXPECT_EQ(m.materials.at(0).baseTexture, 0);
    const Image& t = m.textures[0].image;
    EXPECT_EQ(t.at(0, 0)[2], 255);  // row 0 (t = 0) is the picture's bottom: blue
    EXPECT_EQ(t.at(0, 1)[0], 255);  // row 1 (t = 1) its top: red
    // glTF's v = 0 (the picture's top) becomes t = 1.
    EXPECT_EQ(m.primitives[0].texCoords[0], glm::vec2(0, 1));
    EXPECT_EQ(m.primitives[0].texCoords[2], glm::vec2(0, 0));

    // Without a decoder the model still loads, untextured, and says so.
    const Model plain = loadModel(dir.path.string() + "/t.gltf", {});
    EXPECT_TRUE(plain.textures.empty());
    EXPECT_EQ(plain.materials.at(0).baseTexture, -1);
    EXPECT_TRUE(hasWarning(plain, "no image decoder"));
}

TEST(GltfLoader, RefusesUrisThatLeaveTheModelsFolder) {
    TempDir dir;
    dir.write("secret.bin", std::string(36, 'x'));
    Gltf g;
    g.triangleScene(kTriangle);
    const std::string inner = "inner/t.gltf";
    EXPECT_HAS(loadError(dir.write(inner, g.text("../secret.bin"))), "leaves the model's folder");
    EXPECT_HAS(loadError(dir.write(inner, g.text("%2e%2e/secret.bin"))), "leaves the model's folder");  // tinygltf url-decodes
    EXPECT_HAS(loadError(dir.write(inner, g.text((dir.path / "secret.bin").string()))), "absolute path");
    EXPECT_HAS(loadError(dir.write(inner, g.text("file:///etc/passwd"))), "URL");
    fs::create_symlink(dir.path / "secret.bin", dir.path / "inner" / "link.bin");
    EXPECT_HAS(loadError(dir.write(inner, g.text("link.bin"))), "resolves outside the model's folder");
    const std::string missing = loadError(dir.write(inner, g.text("nothere.bin")));
    EXPECT_HAS(missing, "t.gltf");
    EXPECT_HAS(missing, "\"nothere.bin\" cannot be read");
    // The same buffer beside the file loads (and the symlink inside the folder would too).
    dir.write("inner/ok.bin", g.bin);
    EXPECT_NO_THROW(loadModel(dir.write(inner, g.text("ok.bin")), withCodecs()));
}

TEST(GltfLoader, RefusesNonTriangleModesWithTheReason) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["meshes"][0]["primitives"][0]["mode"] = 1;
    const std::string e = loadError(dir.write("t.gltf", g.text()));
    EXPECT_HAS(e, "no triangles to draw");
    EXPECT_HAS(e, "mesh 0 primitive 0: mode 1 (lines), only triangle lists are drawn");
    // Beside a triangle primitive it is skipped, and said.
    g.doc["meshes"][0]["primitives"].push_back(g.doc["meshes"][0]["primitives"][0]);
    g.doc["meshes"][0]["primitives"][1]["mode"] = 4;
    const Model m = loadModel(dir.write("t.gltf", g.text()), withCodecs());
    EXPECT_EQ(m.primitives.size(), 1u);
    EXPECT_TRUE(hasWarning(m, "skipped mesh 0 primitive 0: mode 1"));
}

TEST(GltfLoader, RefusesAccessorsOutsideTheirBuffer) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["accessors"][0]["count"] = 4;
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "accessor 0 (POSITION of mesh 0 primitive 0): 4 elements");
    g.doc["accessors"][0]["count"] = 3;
    g.doc["accessors"][0]["byteOffset"] = 4;
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "run past the end of bufferView 0");
    g.doc["accessors"][0]["byteOffset"] = 0;
    g.doc["bufferViews"][0]["byteLength"] = 400;
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "bufferView 0: bytes 0..400 run past the end of buffer 0");
}

TEST(GltfLoader, RefusesIndicesOutOfRange) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["meshes"][0]["primitives"][0]["indices"] = g.indices({0, 1, 3});
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "element 2 is 3, out of range (3 vertices)");
}

TEST(GltfLoader, RefusesNodeGraphsThatAreNotTrees) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["nodes"] = {{{"children", {1}}}, {{"children", {0}}, {"mesh", 0}}};
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "lists node 0 as a root, but it is a child of node 1");
    g.doc["nodes"] = {{{"children", {1, 1}}}, {{"mesh", 0}}};
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "node 1 has two parents");
}

TEST(GltfLoader, NodeDepthTrianglesTextureSideAndGpuBytesHaveLimits) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    json nodes = json::array();
    for (int i = 0; i < 10; ++i) nodes.push_back({{"children", {i + 1}}});
    nodes.push_back({{"mesh", 0}});
    g.doc["nodes"] = nodes;
    const std::string path = dir.write("t.gltf", g.text());
    ModelLoadOptions o = withCodecs();
    EXPECT_NO_THROW(loadModel(path, o));
    o.limits.maxNodeDepth = 10;
    EXPECT_HAS(loadError(path, o), "node 10 is nested 11 deep, over the limit of 10");
    o = withCodecs();
    o.limits.maxFileBytes = 100;
    EXPECT_HAS(loadError(path, o), "over the limit of 100 bytes");
    o = withCodecs();
    o.limits.maxTriangles = 0;
    EXPECT_HAS(loadError(path, o), "over the limit of 0 triangles");
    o = withCodecs();
    o.limits.maxGpuBytes = 100;  // 3 vertices * 32 + 3 indices * 4 = 108
    EXPECT_HAS(loadError(path, o), "needs 108 bytes of GPU memory on top of the 0 before it, over the limit of 100");

    dir.write("big.png", encodePng(Image(65, 2)));
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    g.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    g.doc["textures"] = {{{"source", 0}}};
    g.doc["images"] = {{{"uri", "big.png"}}};
    o = withCodecs();
    o.limits.maxTextureSide = 64;
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text()), o), "texture image 0 \"big.png\" cannot be decoded");
}

TEST(GltfLoader, AMillionInstancesAreRefusedQuicklyByThePrimitiveLimit) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    json children = json::array();
    json nodes = json::array({json::object()});
    for (int i = 1; i <= 200000; ++i) {
        children.push_back(i);
        nodes.push_back({{"mesh", 0}});
    }
    nodes[0]["children"] = children;
    g.doc["nodes"] = nodes;
    const std::string path = dir.write("t.gltf", g.text());
    const auto start = std::chrono::steady_clock::now();
    EXPECT_HAS(loadError(path), "over the limit of 100000 primitives (at mesh 0 primitive 0)");
    // A guard against a hang, loose enough for ASan on a loaded machine (4 s in release here).
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60)) << "linear in the instances";
}

TEST(GltfLoader, TexturesPastTheGpuBudgetAreRefusedFromTheirHeader) {
    TempDir dir;
    dir.write("a.png", encodePng(Image(64, 64)));
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    g.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    g.doc["textures"] = {{{"source", 0}}};
    g.doc["images"] = {{{"uri", "a.png"}}};
    ModelLoadOptions o = withCodecs();
    o.limits.maxGpuBytes = 64 * 64 * 16;  // level 0 fits, the mip chain does not: refused before decoding
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text()), o), "texture image 0 \"a.png\" cannot be decoded: decodePng(): 64x64 pixels, over the");
    o.limits.maxGpuBytes = 64 * 64 * 22;  // the whole chain and the triangle fit
    EXPECT_NO_THROW(loadModel(dir.write("t.gltf", g.text()), o));
}

TEST(GltfLoader, RefusesDeeplyNestedJsonBeforeTinygltfRecursesIntoIt) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    std::string text = g.text();
    text.insert(1, "\"extras\": " + std::string(100000, '[') + std::string(100000, ']') + ",");
    EXPECT_HAS(loadError(dir.write("t.gltf", text)), "JSON nested deeper than 64 levels");
}

TEST(GltfLoader, RefusesRequiredExtensionsItCannotReadNamingEach) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    g.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    // A Draco file's accessors have no bufferView: the reason must be Draco, not the accessor tinygltf trips over.
    g.doc["accessors"][0].erase("bufferView");
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "its meshes are Draco-compressed (KHR_draco_mesh_compression)");
    g.doc["extensionsRequired"] = {"KHR_texture_basisu"};
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "KTX2/Basis Universal (KHR_texture_basisu)");
    Gltf other;
    other.triangleScene(kTriangle);
    other.doc["extensionsRequired"] = {"EXT_made_up", "KHR_lights_punctual"};
    EXPECT_HAS(loadError(dir.write("t.gltf", other.text())), "requires extensions glserve does not support: EXT_made_up");
}

TEST(GltfLoader, RequiredExtensionsThatChangeNoPixelOfOursAreIgnoredAndSaid) {
    // Blender lists KHR_lights_punctual as required when a scene has lights; glserve lights every model itself.
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["extensionsRequired"] = {"KHR_lights_punctual", "KHR_materials_emissive_strength"};
    g.doc["extensionsUsed"] = {"KHR_lights_punctual", "KHR_materials_emissive_strength"};
    const Model m = loadModel(dir.write("t.gltf", g.text()));
    EXPECT_EQ(m.triangleCount(), 1u);
    EXPECT_TRUE(hasWarning(m, "its lights (KHR_lights_punctual) are ignored"));
    EXPECT_TRUE(hasWarning(m, "emission (KHR_materials_emissive_strength) is ignored"));
}

TEST(GltfLoader, QuantizedAttributesReadAsTheFloatsTheyStandFor) {
    // KHR_mesh_quantization as gltfpack writes it: positions as unnormalized shorts scaled back by
    // the node, normals as normalized bytes. The same triangle as kTriangle with +z normals.
    TempDir dir;
    Gltf g;
    const std::int16_t packed[] = {0, 0, 0, 1000, 0, 0, 0, 1000, 0};
    const std::int8_t normals[] = {0, 0, 127, 0, 0, 0, 127, 0, 0, 0, 127, 0};  // 4 bytes a normal: x, y, z, padding
    const int pv = g.view({reinterpret_cast<const char*>(packed), sizeof packed});
    g.doc["accessors"].push_back({{"bufferView", pv}, {"componentType", 5122}, {"count", 3}, {"type", "VEC3"}});
    const int nv = g.view({reinterpret_cast<const char*>(normals), sizeof normals});
    g.doc["bufferViews"][nv]["byteStride"] = 4;
    g.doc["accessors"].push_back(
        {{"bufferView", nv}, {"componentType", 5120}, {"normalized", true}, {"count", 3}, {"type", "VEC3"}});
    g.doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}}}}}};
    g.doc["nodes"] = {{{"mesh", 0}, {"scale", {0.001, 0.001, 0.001}}}};
    g.doc["scenes"] = {{{"nodes", {0}}}};
    g.doc["scene"] = 0;
    g.doc["extensionsUsed"] = {"KHR_mesh_quantization"};
    g.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
    const Model m = loadModel(dir.write("q.gltf", g.text()));
    ASSERT_EQ(m.triangleCount(), 1u);
    const Primitive& p = m.primitives[0];
    for (std::size_t v = 0; v < 3; ++v) {
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.positions[v][k], kTriangle[3 * v + std::size_t(k)], 1e-6) << v;
        EXPECT_NEAR(p.normals[v].z, 1.0f, 1e-6f);
    }
    // Without the extension, integer positions are not glTF 2.0: refused naming the accessor.
    g.doc.erase("extensionsUsed");
    g.doc.erase("extensionsRequired");
    EXPECT_HAS(loadError(dir.write("q.gltf", g.text())), "accessor 0 (POSITION of mesh 0 primitive 0): componentType 5122 is not allowed here");
}

// A triangle as gltfpack -c writes it (EXT_meshopt_compression): its positions
// exponent-filtered, its normals octahedral, its indices as TRIANGLES, each
// stream in buffer 0 and decoded into fallback buffer 1, which has no uri.
struct MeshoptTriangle {
    Gltf g;
    json views = json::array();

    // A compressed view of `decoded` bytes at `offset` in the fallback buffer.
    void compressed(const std::string& stream, std::size_t offset, std::size_t decoded, std::size_t stride,
                    std::size_t count, const char* mode, const char* filter) {
        const int at = g.view(stream);
        json& v = g.doc["bufferViews"][at];
        json e = {{"buffer", 0}, {"byteOffset", v["byteOffset"]}, {"byteLength", stream.size()},
                  {"byteStride", stride}, {"count", count}, {"mode", mode}};
        if (filter) e["filter"] = filter;
        v = {{"buffer", 1}, {"byteOffset", offset}, {"byteLength", decoded},
             {"extensions", {{"EXT_meshopt_compression", e}}}};
        if (std::string(mode) == "ATTRIBUTES") v["byteStride"] = stride;
    }

    // `sequence`: the indices as INDICES (meshopt_encodeIndexSequence), not TRIANGLES.
    explicit MeshoptTriangle(bool sequence = false) {
        std::vector<std::uint32_t> positions(9);
        meshopt_encodeFilterExp(positions.data(), 3, 12, 24, std::vector<float>(kTriangle.begin(), kTriangle.end()).data());
        const float up[] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
        std::int8_t normals[12];
        meshopt_encodeFilterOct(normals, 3, 4, 8, up);
        const std::uint32_t indices[] = {0, 1, 2};
        compressed(encodeVertices(positions.data(), 3, 12), 0, 36, 12, 3, "ATTRIBUTES", "EXPONENTIAL");
        compressed(encodeVertices(normals, 3, 4), 36, 12, 4, 3, "ATTRIBUTES", "OCTAHEDRAL");
        std::string ib(std::max(meshopt_encodeIndexBufferBound(3, 3), meshopt_encodeIndexSequenceBound(3, 3)), '\0');
        auto* out = reinterpret_cast<unsigned char*>(ib.data());
        ib.resize(sequence ? meshopt_encodeIndexSequence(out, ib.size(), indices, 3)
                           : meshopt_encodeIndexBuffer(out, ib.size(), indices, 3));
        compressed(ib, 48, 12, 4, 3, sequence ? "INDICES" : "TRIANGLES", nullptr);
        g.doc["accessors"] = {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
                              {{"bufferView", 1}, {"componentType", 5120}, {"normalized", true}, {"count", 3}, {"type", "VEC3"}},
                              {{"bufferView", 2}, {"componentType", 5125}, {"count", 3}, {"type", "SCALAR"}}};
        g.doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", 2}}}}}};
        g.doc["nodes"] = {{{"mesh", 0}}};
        g.doc["scenes"] = {{{"nodes", {0}}}};
        g.doc["scene"] = 0;
        g.doc["extensionsUsed"] = g.doc["extensionsRequired"] = {"KHR_mesh_quantization", "EXT_meshopt_compression"};
    }

    static std::string encodeVertices(const void* data, std::size_t count, std::size_t stride) {
        std::string out(meshopt_encodeVertexBufferBound(count, stride), '\0');
        out.resize(meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(out.data()), out.size(), data, count, stride));
        return out;
    }

    std::string text(std::uint64_t fallbackBytes = 60) {
        g.doc["buffers"] = {{{"byteLength", g.bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(g.bin)}},
                            {{"byteLength", fallbackBytes}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}};
        return g.doc.dump();
    }
};

TEST(GltfLoader, MeshoptCompressedViewsDecodeToTheFloatsTheyEncode) {
    TempDir dir;
    EXPECT_EQ(loadModel(dir.write("s.gltf", MeshoptTriangle(true).text())).triangleCount(), 1u);  // an index sequence
    MeshoptTriangle t;
    const Model m = loadModel(dir.write("c.gltf", t.text()));
    ASSERT_EQ(m.triangleCount(), 1u);
    const Primitive& p = m.primitives[0];
    for (std::size_t v = 0; v < 3; ++v) {
        for (int k = 0; k < 3; ++k) EXPECT_EQ(p.positions[v][k], kTriangle[3 * v + std::size_t(k)]) << v;
        EXPECT_NEAR(p.normals[v].z, 1.0f, 1e-6f) << v;
    }
}

TEST(GltfLoader, MalformedMeshoptViewsAreRefusedNamingTheView) {
    TempDir dir;
    const auto refusal = [&](auto change, std::uint64_t fallbackBytes = 60) {
        MeshoptTriangle t;
        change(t);
        return loadError(dir.write("c.gltf", t.text(fallbackBytes)));
    };
    EXPECT_HAS(refusal([](MeshoptTriangle& t) { t.g.bin[0] ^= 0x55; }),
               "bufferView 0 (EXT_meshopt_compression): the compressed stream is malformed");
    EXPECT_HAS(refusal([](MeshoptTriangle& t) { t.g.doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["byteStride"] = 6; }),
               "bufferView 0 (EXT_meshopt_compression): byteStride 6 of ATTRIBUTES is not a multiple of 4");
    EXPECT_HAS(refusal([](MeshoptTriangle& t) { t.g.doc["bufferViews"][2]["extensions"]["EXT_meshopt_compression"]["count"] = 4; }),
               "bufferView 2 (EXT_meshopt_compression): TRIANGLES count 4 is not a multiple of 3");
    EXPECT_HAS(refusal([](MeshoptTriangle& t) { t.g.doc["bufferViews"][1]["extensions"]["EXT_meshopt_compression"]["count"] = 30; }),
               "bufferView 1 (EXT_meshopt_compression): 30 elements of 4 bytes do not fit the view's 12 bytes");
    EXPECT_HAS(refusal([](MeshoptTriangle& t) { t.g.doc["bufferViews"][1]["extensions"]["EXT_meshopt_compression"]["byteLength"] = 1 << 20; }),
               "bufferView 1 (EXT_meshopt_compression): compressed bytes");
    EXPECT_HAS(refusal([](MeshoptTriangle& t) { t.g.doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["filter"] = "QUATERNION"; }),
               "QUATERNION needs byteStride 8, not 12");
    EXPECT_HAS(refusal([](MeshoptTriangle&) {}, 1ull << 40),
               "bufferView 0 (EXT_meshopt_compression): fallback buffers declare more than");
    EXPECT_HAS(refusal([](MeshoptTriangle& t) { t.g.doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"]["byteOffset"] = -4; }),
               "bufferView 0 (EXT_meshopt_compression): byteOffset must be an unsigned integer");
    EXPECT_HAS(refusal([](MeshoptTriangle&) {}, 40), "bufferView 1 (EXT_meshopt_compression): its bytes run past the end of buffer 1");
}

TEST(GltfLoader, AlphaModesBecomeTheMaterialsCoverageCutoff) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    g.doc["materials"] = {{{"alphaMode", "MASK"}, {"alphaCutoff", 0.25},
                           {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 0.75}}}}}};
    const Model mask = loadModel(dir.write("t.gltf", g.text()));
    EXPECT_EQ(mask.materials[0].alpha, PhongMaterial::Alpha::Mask);
    EXPECT_EQ(mask.materials[0].coverageCutoff(), 0.25);
    EXPECT_EQ(mask.materials[0].baseAlpha, 0.75);
    // BLEND is drawn as MASK at 0.5, and said; OPAQUE (the default) tests nothing.
    g.doc["materials"][0]["alphaMode"] = "BLEND";
    const Model blend = loadModel(dir.write("t.gltf", g.text()));
    EXPECT_EQ(blend.materials[0].coverageCutoff(), 0.5);
    EXPECT_TRUE(hasWarning(blend, "has alphaMode BLEND, drawn as MASK at 0.5"));
    g.doc["materials"][0].erase("alphaMode");
    EXPECT_EQ(loadModel(dir.write("t.gltf", g.text())).materials[0].coverageCutoff(), 0.0);
    g.doc["materials"][0]["alphaMode"] = "CUTOUT";
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "material 0: alphaMode \"CUTOUT\" is not OPAQUE, MASK or BLEND");
    g.doc["materials"][0]["alphaMode"] = "MASK";
    g.doc["materials"][0]["alphaCutoff"] = -1;
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "material 0: alphaCutoff must be a finite number at least 0");
}

TEST(GltfLoader, ATextureTransformMovesTheTextureCoordinates) {
    // KHR_texture_transform (gltfpack maps quantized coordinates back with it): offset (0.5, 0),
    // scale (2, 1), then glTF's v down turned into GL's t up.
    TempDir dir;
    Gltf g;
    Image white(1, 1, 4);
    white.pixels = {255, 255, 255, 255};
    const std::string png = encodePng(white);
    const int positions = g.floats(kTriangle, "VEC3"), uvs = g.floats({0, 0, 1, 0, 0, 1}, "VEC2");
    g.doc["images"] = {{{"uri", "data:image/png;base64," + base64(png)}}};
    g.doc["textures"] = {{{"source", 0}}};
    g.doc["materials"] = {{{"pbrMetallicRoughness",
                            {{"baseColorTexture",
                              {{"index", 0},
                               {"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0.0}}, {"scale", {2.0, 1.0}}}}}}}}}}}};
    g.doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", positions}, {"TEXCOORD_0", uvs}}}, {"material", 0}}}}}};
    g.doc["nodes"] = {{{"mesh", 0}}};
    g.doc["scenes"] = {{{"nodes", {0}}}};
    g.doc["scene"] = 0;
    g.doc["extensionsUsed"] = {"KHR_texture_transform"};
    g.doc["extensionsRequired"] = {"KHR_texture_transform"};
    const Model m = loadModel(dir.write("t.gltf", g.text()), withCodecs());
    const std::vector<glm::vec2>& t = m.primitives.at(0).texCoords;
    ASSERT_EQ(t.size(), 3u);
    EXPECT_EQ(t[0], glm::vec2(0.5f, 1.0f));  // uv (0, 0) -> (0.5, 0) -> t = 1
    EXPECT_EQ(t[1], glm::vec2(2.5f, 1.0f));  // uv (1, 0) -> (2.5, 0)
    EXPECT_EQ(t[2], glm::vec2(0.5f, 0.0f));  // uv (0, 1) -> (0.5, 1) -> t = 0
    for (const auto& w : m.warnings) EXPECT_EQ(w.find("KHR_texture_transform"), std::string::npos) << w;
}

TEST(GltfLoader, AGltf1FileIsToldToConvert) {
    TempDir dir;
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["asset"] = {{"version", 1}};  // glTF 1.0 files wrote a number
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "glTF 1.0 is not supported; convert it to glTF 2.0");
    g.doc["asset"] = {{"version", "1.0"}};
    EXPECT_HAS(loadError(dir.write("t.gltf", g.text())), "glTF 1.0 is not supported");
}

TEST(GltfLoader, ChecksTheGlbChunkTable) {
    Gltf g;
    g.triangleScene(kTriangle);
    g.doc["buffers"] = {{{"byteLength", g.bin.size()}}};
    std::string jsonText = g.doc.dump();
    while (jsonText.size() % 4) jsonText += ' ';
    auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    auto glb = [&](std::uint32_t binLength) {
        std::string b = "glTF" + u32(2) + u32(0) + u32(static_cast<std::uint32_t>(jsonText.size())) + "JSON" + jsonText +
                        u32(binLength) + "BIN" + std::string(1, '\0') + g.bin;
        const std::uint32_t total = static_cast<std::uint32_t>(b.size());
        std::memcpy(b.data() + 8, &total, 4);
        return b;
    };
    auto parse = [](const std::string& b) {
        return parseGltf({reinterpret_cast<const std::uint8_t*>(b.data()), b.size()}, "", "t.glb", withCodecs());
    };
    EXPECT_EQ(parse(glb(static_cast<std::uint32_t>(g.bin.size()))).triangleCount(), 1u);
    // A BIN length 8 past the end: tinygltf 2.7 alone would read those 8 bytes.
    try {
        parse(glb(static_cast<std::uint32_t>(g.bin.size() + 8)));
        ADD_FAILURE() << "no error";
    } catch (const ModelError& e) {
        EXPECT_HAS(e.what(), "the BIN chunk's length runs past the file");
    }
}

// ---------------------------------------------------------------- OBJ

TEST(ObjLoader, ResolvesAbsoluteAndRelativeIndicesAndTriangulatesPolygons) {
    const Model m = parseObj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf -4 -2 -1\n", "", "t.obj", withCodecs());
    ASSERT_EQ(m.primitives.size(), 1u);
    EXPECT_EQ(m.triangleCount(), 3u);
    EXPECT_EQ(m.primitives[0].indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 2, 3}));
    EXPECT_TRUE(hasWarning(m, "without normals; computed"));
    for (const auto& n : m.primitives[0].normals) EXPECT_NEAR(glm::length(n - glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
}

TEST(ObjLoader, RefusesIndicesOutsideWhatIsDefinedWithTheLine) {
    EXPECT_HAS(parseObjError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -5 -6 -7\n"),
               "test.obj: line 4: vertex index -5 is out of range (3 defined so far)");
    EXPECT_HAS(parseObjError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"), "line 4: vertex index 4 is out of range");
    EXPECT_HAS(parseObjError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n"), "line 4: \"0\" is not a vertex index");
    EXPECT_HAS(parseObjError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n"), "texture coordinate index 1 is out of range");
    EXPECT_HAS(parseObjError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/ 2/ 3/\n"), "is not v, v/vt, v//vn or v/vt/vn");
}

TEST(ObjLoader, ReadsNumbersStrictly) {
    const Model m = parseObj("v +1 2. -3.0e0\nv 1e2 .5 0\nv 0 1E1 0\nf 1 2 3\n", "", "t.obj", withCodecs());
    EXPECT_EQ(m.primitives[0].positions[0], glm::vec3(1, 2, -3));
    EXPECT_HAS(parseObjError("v 1 2 3.1+e2\n"), "line 1: \"3.1+e2\" is not a number");
    EXPECT_HAS(parseObjError("v 1 2 nan\n"), "is not a finite number");
    EXPECT_HAS(parseObjError("v 1 2 1e40\n"), "is not a finite number within 1e30");
    EXPECT_HAS(parseObjError("v 0x10 2 3\n"), "\"0x10\" is not a number");
}

TEST(ObjLoader, MapsMtlDirectlyAndReadsMapKdInsideTheFolder) {
    TempDir dir;
    Image picture(1, 1);
    picture.pixels = {10, 20, 30, 255};
    dir.write("tex/brick.png", encodePng(picture));
    dir.write("m.mtl", "newmtl red\nKa 0.1 0.2 0.3\nKd 1 0 0\nKs 0.5 0.5 0.5\nNs 20\nmap_Kd -s 1 1 1 .\\tex\\brick.png\n"
                       "newmtl bad\nmap_Kd ../outside.png\n");
    const std::string obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl red\nf 1/1 2/2 3/3\n";
    const Model m = loadModel(dir.write("m.obj", obj), withCodecs());
    ASSERT_EQ(m.materials.size(), 1u);
    const PhongMaterial& red = m.materials[0];
    EXPECT_EQ(red.ambient, glm::dvec3(0.1, 0.2, 0.3));
    EXPECT_EQ(red.diffuse, glm::dvec3(1, 0, 0));
    EXPECT_EQ(red.specular, glm::dvec3(0.5));
    EXPECT_EQ(red.shininess, 20.0);
    ASSERT_EQ(red.baseTexture, 0);
    EXPECT_EQ(m.textures[0].image.pixels, (std::vector<std::uint8_t>{10, 20, 30, 255}));
    EXPECT_EQ(m.primitives[0].texCoords[1], glm::vec2(1, 0));  // OBJ's v is already GL's t
    EXPECT_TRUE(hasWarning(m, "map_Kd options"));

    const std::string e = loadError(dir.write("m.obj", obj + "usemtl bad\nf 1 2 3\n"));
    EXPECT_HAS(e, "m.obj: line 10: map_Kd \"../outside.png\" is refused: it leaves the model's folder");
    EXPECT_HAS(loadError(dir.write("m.obj", "mtllib /etc/passwd\n")), "mtllib \"/etc/passwd\" is refused: it is an absolute path");
}

TEST(ObjLoader, AMissingMaterialFileIsAWarningAndItsMaterialsWhite) {
    // 3 of 10 OBJ files from packages no test here uses name an .mtl they do not ship; every viewer draws them.
    const TempDir dir;
    const Model m = loadModel(dir.write("m.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n"), withCodecs());
    EXPECT_EQ(m.triangleCount(), 1u);
    EXPECT_TRUE(hasWarning(m, "m.obj: line 1: mtllib \"gone.mtl\" cannot be read: No such file or directory; its materials are drawn white"));
    EXPECT_EQ(m.materials.at(0).diffuse, glm::dvec3(1.0));
    // Refused names stay refusals: a reference is hostile until it resolves inside the folder.
    EXPECT_HAS(loadError(dir.write("m.obj", "mtllib ../gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")), "is refused");
}

TEST(ObjLoader, RepairsAndSaysWhatItSkipped) {
    const Model m = parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\np 3\nf 1 2 3 1 2\nusemtl nothere\nf 1 2 3\ncurv 0 1 1 2\n",
                             "", "t.obj", withCodecs());
    EXPECT_EQ(m.triangleCount(), 2u);  // 1 2 3 1 2: (1,2,3), (1,3,1) dropped, (1,1,2) dropped
    EXPECT_TRUE(hasWarning(m, "2 point and line elements (p, l) skipped"));
    EXPECT_TRUE(hasWarning(m, "2 triangle(s) with a repeated corner dropped"));
    EXPECT_TRUE(hasWarning(m, "usemtl names no material of its mtllib: \"nothere\""));
    EXPECT_TRUE(hasWarning(m, "ignored: OBJ curv"));
    EXPECT_HAS(parseObjError("v 0 0 0\nv 1 0 0\np 1 2\n"), "no triangles to draw (the file has only points or lines)");
}

TEST(ObjLoader, ATwoHundredThousandCornerFaceIsLinearWork) {
    // Quadratic ear clipping (tinyobjloader's) would take about 84 s at -O2; a fan takes milliseconds.
    std::string obj;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n, r = 1 + 0.3 * (i % 2);  // a star: not convex
        obj += "v " + std::to_string(r * std::cos(a)) + " " + std::to_string(r * std::sin(a)) + " 0\n";
    }
    obj += "f";
    for (int i = 1; i <= n; ++i) {
        obj += ' ';  // appended apart: GCC 12 warns (-Wrestrict, a false positive) on " " + to_string
        obj += std::to_string(i);
    }
    const auto start = std::chrono::steady_clock::now();
    const Model m = parseObj(obj, "", "star.obj", withCodecs());
    EXPECT_EQ(m.triangleCount(), static_cast<std::size_t>(n - 2));
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
}

TEST(ModelHash, ChangesWithOneTexelOrOneCoordinate) {
    TempDir dir;
    Image picture(2, 2);
    picture.pixels.assign(16, 200);
    const std::string obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n";
    dir.write("m.mtl", "newmtl a\nmap_Kd t.png\n");
    dir.write("t.png", encodePng(picture));
    const std::string path = dir.write("m.obj", obj);
    const std::uint64_t base = loadModel(path, withCodecs()).contentHash;
    EXPECT_EQ(loadModel(path, withCodecs()).contentHash, base);
    picture.pixels[5] = 201;
    dir.write("t.png", encodePng(picture));
    EXPECT_NE(loadModel(path, withCodecs()).contentHash, base);
    picture.pixels[5] = 200;
    dir.write("t.png", encodePng(picture));
    dir.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1.0001 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n");
    EXPECT_NE(loadModel(path, withCodecs()).contentHash, base);
}

}  // namespace
}  // namespace glserve
