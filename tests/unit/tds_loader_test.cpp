// The 3D Studio loader on files built chunk by chunk here (smoothing groups, a mirroring local
// matrix, materials and a DOS-cased texture name, every length and count checked), then on every
// .3ds of Debian's glmark2-data and assimp-testmodels.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "codec/image_decode.h"
#include "codec/png_codec.h"
#include "model/model.h"
#include "tests/support/loader_expect.h"

namespace glserve {
namespace {

using Bytes = std::vector<std::uint8_t>;

void put16(Bytes& b, std::uint16_t v) {
    b.push_back(std::uint8_t(v));
    b.push_back(std::uint8_t(v >> 8));
}
void put32(Bytes& b, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) b.push_back(std::uint8_t(v >> (8 * k)));
}
void putFloat(Bytes& b, float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    put32(b, bits);
}
void putName(Bytes& b, const std::string& s) {
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
}

Bytes chunk(std::uint16_t id, const Bytes& data) {
    Bytes out;
    put16(out, id);
    put32(out, static_cast<std::uint32_t>(data.size() + 6));
    out.insert(out.end(), data.begin(), data.end());
    return out;
}
Bytes cat(std::initializer_list<Bytes> parts) {
    Bytes out;
    for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
}

// Two triangles of a quad folded 90 degrees along x = 0 (the z = 0 floor and the x = 0 wall),
// in smoothing groups `a` and `b`, with `matrix` as its local coordinate system (empty: none).
Bytes foldedMesh(std::uint32_t a, std::uint32_t b, const std::vector<float>& matrix = {}, const std::string& material = "") {
    Bytes vertices;
    put16(vertices, 4);
    for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f}) putFloat(vertices, v);
    Bytes faces;
    put16(faces, 2);
    for (std::uint16_t v : {0, 1, 2, 0}) put16(faces, v);  // the floor, counter-clockwise from +z
    for (std::uint16_t v : {0, 2, 3, 0}) put16(faces, v);  // the wall, counter-clockwise from +x
    Bytes smoothing;
    put32(smoothing, a);
    put32(smoothing, b);
    faces = cat({faces, chunk(0x4150, smoothing)});
    if (!material.empty()) {
        Bytes m;
        putName(m, material);
        put16(m, 2);
        put16(m, 0);
        put16(m, 1);
        faces = cat({faces, chunk(0x4130, m)});
    }
    Bytes mesh = cat({chunk(0x4110, vertices), chunk(0x4120, faces)});
    if (!matrix.empty()) {
        Bytes m;
        for (float v : matrix) putFloat(m, v);
        mesh = cat({mesh, chunk(0x4160, m)});
    }
    Bytes object;
    putName(object, "fold");
    object = cat({object, chunk(0x4100, mesh)});
    return chunk(0x4000, object);
}

Bytes file(const Bytes& editorContent) { return chunk(0x4D4D, chunk(0x3D3D, editorContent)); }

Model parse(const Bytes& bytes, const std::string& folder = "") {
    ModelLoadOptions options;
    options.decodeImage = textureImageDecoder();
    return parse3ds(bytes, folder, "test.3ds", options);
}

std::string refusal(const Bytes& bytes) {
    return test_support::refusalOf([&] { parse(bytes); });
}

TEST(TdsLoader, FacesInOneSmoothingGroupShareANormalAndFacesInNoneAreFlat) {
    const Model smooth = parse(file(foldedMesh(1, 1)));
    ASSERT_EQ(smooth.primitives.size(), 1u);
    EXPECT_EQ(smooth.primitives[0].positions.size(), 4u);  // the fold's two vertices shared
    const Model sharp = parse(file(foldedMesh(1, 2)));
    EXPECT_EQ(sharp.primitives[0].positions.size(), 6u);   // no group in common: split along the fold
    const Model flat = parse(file(foldedMesh(0, 0)));
    EXPECT_EQ(flat.primitives[0].positions.size(), 6u);
    for (const glm::vec3& n : flat.primitives[0].normals) EXPECT_TRUE(n == glm::vec3(0, 0, 1) || n == glm::vec3(1, 0, 0)) << n.x << n.y << n.z;
    // A vertex of the fold (the origin, the first made): halfway between the floor's +z and the wall's +x.
    const glm::vec3 origin = smooth.primitives[0].normals[0];
    EXPECT_NEAR(origin.x, std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(origin.z, std::sqrt(0.5f), 1e-6f);
}

TEST(TdsLoader, AMirroringLocalMatrixReversesTheFaces) {
    // 3D Studio stores an object's vertices in world space; an object mirrored in the editor
    // (its local axes of determinant -1) has them mirrored, and its faces are reversed to face out.
    const std::vector<float> identity = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    const std::vector<float> mirror = {-1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    const Model plain = parse(file(foldedMesh(0, 0, identity))), mirrored = parse(file(foldedMesh(0, 0, mirror)));
    const Primitive &a = plain.primitives[0], &b = mirrored.primitives[0];
    ASSERT_EQ(a.indices.size(), b.indices.size());
    const auto faceNormal = [](const Primitive& p, std::size_t t) {
        const glm::vec3 x = p.positions[p.indices[t]], y = p.positions[p.indices[t + 1]], z = p.positions[p.indices[t + 2]];
        return glm::normalize(glm::cross(y - x, z - x));
    };
    EXPECT_EQ(faceNormal(a, 0), glm::vec3(0, 0, 1));
    EXPECT_EQ(faceNormal(b, 0), glm::vec3(0, 0, -1));  // wound the other way
    EXPECT_EQ(b.normals[b.indices[0]], glm::vec3(0, 0, -1));  // and its normals with it
    EXPECT_NE(test_support::joined(mirrored.info).find("1 mirrored object(s)"), std::string::npos) << test_support::joined(mirrored.info);
}

TEST(TdsLoader, MaterialsAndATextureNamedInAnotherCase) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("glserve-3ds-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    Image texel(1, 1, 4);
    texel.pixels = {10, 20, 30, 255};
    std::ofstream(dir / "BRICKS.PNG", std::ios::binary) << encodePng(texel);
    Bytes name;
    putName(name, "red");
    Bytes diffuse;
    for (float v : {1.f, 0.f, 0.f}) putFloat(diffuse, v);
    Bytes ambientBytes = {51, 0, 0};
    Bytes shininess;
    put16(shininess, 50);
    Bytes strength;
    put16(strength, 40);
    Bytes mapName;
    putName(mapName, "bricks.png");
    const Bytes material = chunk(0xAFFF, cat({chunk(0xA000, name), chunk(0xA010, chunk(0x0011, ambientBytes)),
                                              chunk(0xA020, chunk(0x0010, diffuse)), chunk(0xA030, chunk(0x0011, {255, 255, 255})),
                                              chunk(0xA040, chunk(0x0030, shininess)), chunk(0xA041, chunk(0x0030, strength)),
                                              chunk(0xA200, chunk(0xA300, mapName))}));
    const Model m = parse(file(cat({foldedMesh(1, 1, {}, "red"), material})), dir.string());  // the material after its use
    ASSERT_EQ(m.materials.size(), 1u);
    const PhongMaterial& red = m.materials[0];
    EXPECT_EQ(red.name, "red");
    EXPECT_EQ(red.diffuse, glm::dvec3(1, 0, 0));
    EXPECT_NEAR(red.ambient.x, 0.2, 1e-12);
    EXPECT_NEAR(red.specular.x, 0.4, 1e-12);  // the highlight's colour times its strength
    EXPECT_NEAR(red.shininess, 64.0, 1e-12);  // 50% of 128
    ASSERT_EQ(red.baseTexture, 0);
    EXPECT_EQ(m.textures[0].image.pixels, (std::vector<std::uint8_t>{10, 20, 30, 255}));
    std::filesystem::remove_all(dir);
}

TEST(TdsLoader, EveryLengthAndCountIsCheckedAgainstItsChunk) {
    Bytes longChild = file(foldedMesh(1, 1));
    longChild[6 + 2] = 0xff;  // the editor chunk claims more than the main chunk holds
    EXPECT_NE(refusal(longChild).find("at byte 6: chunk 0x3D3D claims"), std::string::npos) << refusal(longChild);
    Bytes vertices;
    put16(vertices, 5000);  // 5,000 vertices in a chunk of 14 bytes
    for (float v : {0.f, 0.f, 0.f}) putFloat(vertices, v);
    Bytes object;
    putName(object, "x");
    object = cat({object, chunk(0x4100, chunk(0x4110, vertices))});
    const std::string counted = refusal(file(chunk(0x4000, object)));
    EXPECT_NE(counted.find("vertices: 5000 of 12 bytes each, but the chunk holds 12"), std::string::npos) << counted;
    EXPECT_NE(refusal(Bytes{1, 2, 3}).find("not a 3D Studio file"), std::string::npos);
    EXPECT_NE(refusal(chunk(0x1234, {})).find("not a 3D Studio file"), std::string::npos);
    Bytes badFace = file(foldedMesh(1, 1));
    // The first face's first index (after the vertex chunk): vertex 9 of 4.
    const std::size_t faceChunk = 6 + 6 + 6 + 5 + 6 + (6 + 2 + 48);
    badFace[faceChunk + 6 + 2] = 9;
    EXPECT_NE(refusal(badFace).find("a face names vertex 9 of 4"), std::string::npos) << refusal(badFace);
    Bytes camera;
    putName(camera, "cam");
    camera = cat({camera, chunk(0x4700, Bytes(32, 0))});
    EXPECT_NE(refusal(file(chunk(0x4000, camera))).find("no mesh to draw; the file holds 1 camera(s) only"), std::string::npos);
}

TEST(TdsLoader, AVertexSharedByEveryFaceIsRefusedBeforeItIsSmoothed) {
    // A fan of 65,535 faces around vertex 0 (1.3 MB): each corner looks at every face around its
    // vertex, 4.3e9 pairs; refused at once instead of taking minutes.
    const std::uint16_t n = 65535;
    Bytes vertices;
    put16(vertices, n);
    for (std::uint32_t i = 0; i < n; ++i) {
        const float a = 6.2831853f * float(i) / n;
        for (float v : {i == 0 ? 0.f : std::cos(a), i == 0 ? 0.f : std::sin(a), 0.f}) putFloat(vertices, v);
    }
    Bytes faces;
    put16(faces, n);
    for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint16_t v : {std::uint16_t(0), std::uint16_t(1 + i % (n - 1)), std::uint16_t(1 + (i + 1) % (n - 1)), std::uint16_t(0)})
            put16(faces, v);
    Bytes object;
    putName(object, "fan");
    object = cat({object, chunk(0x4100, cat({chunk(0x4110, vertices), chunk(0x4120, faces)}))});
    const auto start = std::chrono::steady_clock::now();
    const std::string reason = refusal(file(chunk(0x4000, object)));
    EXPECT_NE(reason.find("shared by so many faces that smoothing them would take over 64000000 face pairs"), std::string::npos) << reason;
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

TEST(TdsLoader, ANanColourIsNoColour) {
    Bytes name;
    putName(name, "m");
    Bytes nan = {0, 0, 0xc0, 0x7f, 0, 0, 0x80, 0x3f, 0, 0, 0x80, 0x3f};  // NaN, 1, 1
    const Bytes material = chunk(0xAFFF, cat({chunk(0xA000, name), chunk(0xA020, chunk(0x0010, nan))}));
    const Model m = parse(file(cat({material, foldedMesh(1, 1, {}, "m")})));
    EXPECT_EQ(m.materials.at(0).diffuse, glm::dvec3(0, 1, 1));
}

// Debian's samples: each renders or is refused with its reason.
TEST(TdsLoader, EverySampleOfGlmark2AndAssimpLoadsOrSaysWhy) {
    // The animation samples hold a camera beside their cube: the cube is drawn, the camera ignored and said.
    const std::map<std::string, std::string> refusedFor = {};
    const std::set<std::string> withCameras = {"CameraRollAnim.3ds", "TargetCameraAnim.3ds", "CameraRollAnimWithChildObject.3ds"};
    std::size_t loaded = 0;
    for (const std::string folder : {"/usr/share/glmark2/models", "/usr/share/assimp/models/3DS"}) {
        ASSERT_TRUE(std::filesystem::exists(folder)) << folder << " is missing: scripts/setup.sh installs glmark2-data and assimp-testmodels";
        for (const auto& entry : std::filesystem::directory_iterator(folder)) {
            std::string ext = entry.path().extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
            if (ext != ".3ds") continue;
            const std::string name = entry.path().filename().string();
            ModelLoadOptions options;
            options.decodeImage = textureImageDecoder();
            options.buildLod = false;
            try {
                const Model m = loadModel(entry.path().string(), options);
                EXPECT_FALSE(refusedFor.count(name)) << name << " loaded; expected: " << refusedFor.at(name);
                EXPECT_GT(m.triangleCount(), 0u) << name;
                if (withCameras.count(name)) {
                    EXPECT_NE(test_support::joined(m.warnings).find("camera(s) and"), std::string::npos) << name << ": " << test_support::joined(m.warnings);
                }
                std::printf("  %s: %zu triangles, %zu primitives, %zu materials, %zu textures%s\n", name.c_str(), m.triangleCount(),
                            m.primitives.size(), m.materials.size(), m.textures.size(), m.warnings.empty() ? "" : "; warns");
                ++loaded;
            } catch (const ModelError& e) {
                ASSERT_TRUE(refusedFor.count(name)) << name << ": " << e.what();
                EXPECT_NE(std::string(e.what()).find(refusedFor.at(name)), std::string::npos) << e.what();
            }
        }
    }
    EXPECT_EQ(loaded, 14u);  // 5 of glmark2-data, 9 of assimp-testmodels
}

}  // namespace
}  // namespace glserve
