// The 3D Studio loader on files built chunk by chunk here (smoothing groups, a mirroring local
// matrix, materials and a DOS-cased texture name, the keyframer's hierarchy, every length and
// count checked), then on every .3ds of Debian's glmark2-data and assimp-testmodels.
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
Bytes foldedMesh(std::uint32_t a, std::uint32_t b, const std::vector<float>& matrix = {}, const std::string& material = "",
                 const std::string& name = "fold") {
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
    putName(object, name);
    object = cat({object, chunk(0x4100, mesh)});
    return chunk(0x4000, object);
}

Bytes file(const Bytes& editorContent) { return chunk(0x4D4D, chunk(0x3D3D, editorContent)); }

// The keyframer: a track (0xB020 position and 0xB022 scale: x, y, z a key; 0xB021 rotation: an
// angle, clockwise as 3D Studio writes it, then an axis) of keys at frames, no spline parameters.
using Keys = std::vector<std::pair<std::int32_t, std::vector<float>>>;
Bytes track(std::uint16_t id, const Keys& keys) {
    Bytes t;
    put16(t, 0);
    put32(t, 0);
    put32(t, 0);
    put32(t, static_cast<std::uint32_t>(keys.size()));
    for (const auto& [frame, values] : keys) {
        put32(t, static_cast<std::uint32_t>(frame));
        put16(t, 0);
        for (float v : values) putFloat(t, v);
    }
    return chunk(id, t);
}
Bytes position(float x, float y, float z) { return track(0xB020, {{0, {x, y, z}}}); }
Bytes rotation(float clockwise, float x, float y, float z) { return track(0xB021, {{0, {clockwise, x, y, z}}}); }
// A node tag (0xB002: an object's) with its id, its header (name, parent id) and what follows.
Bytes node(std::uint16_t id, const std::string& name, std::uint16_t parent, const Bytes& rest = {}, std::uint16_t tag = 0xB002) {
    Bytes idData;
    put16(idData, id);
    Bytes header;
    putName(header, name);
    put16(header, 0);
    put16(header, 0);
    put16(header, parent);
    return chunk(tag, cat({chunk(0xB030, idData), chunk(0xB010, header), rest}));
}
constexpr std::uint16_t kRoot = 0xFFFF;
Bytes withKeyframer(const Bytes& editorContent, const Bytes& nodes) {
    return chunk(0x4D4D, cat({chunk(0x3D3D, editorContent), chunk(0xB000, nodes)}));
}
// Where the keyframer's first node starts in withKeyframer(editorContent, ...).
std::size_t firstNodeAt(const Bytes& editorContent) { return 6 + 6 + editorContent.size() + 6; }

// Whether some vertex of the model lies within 1e-5 of `p`.
bool hasVertex(const Model& m, glm::vec3 p) {
    for (const Primitive& prim : m.primitives)
        for (const glm::vec3& v : prim.positions)
            if (glm::length(v - p) < 1e-5f) return true;
    return false;
}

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

// The fold's vertices, (0,0,0), (1,0,0), (0,1,0) and (0,0,1), where the keyframer puts them.
TEST(TdsLoader, APositionTrackMovesTheObjectByItsMeshMatrixUndone) {
    // 3D Studio stores the vertices already placed by the mesh matrix (here its origin at x = 2):
    // a node at the mesh matrix's own position leaves them where they are ...
    const std::vector<float> atTwo = {1, 0, 0, 0, 1, 0, 0, 0, 1, 2, 0, 0};
    const Bytes mesh = foldedMesh(0, 0, atTwo);
    const Model still = parse(withKeyframer(mesh, node(0, "fold", kRoot, position(2, 0, 0))));
    EXPECT_TRUE(hasVertex(still, {0, 0, 0}) && hasVertex(still, {1, 0, 0}) && hasVertex(still, {0, 0, 1}));
    const std::string stillInfo = test_support::joined(still.info);
    EXPECT_NE(stillInfo.find("the keyframer placed 1 object(s) as at frame 0, 0 of them away"), std::string::npos) << stillInfo;
    EXPECT_EQ(test_support::joined(still.warnings).find("keyframer"), std::string::npos) << test_support::joined(still.warnings);
    // ... and one at x = 7 moves them by 5.
    const Model moved = parse(withKeyframer(mesh, node(0, "fold", kRoot, position(7, 0, 0))));
    EXPECT_TRUE(hasVertex(moved, {5, 0, 0}) && hasVertex(moved, {6, 0, 0}) && hasVertex(moved, {5, 1, 0}));
    EXPECT_FALSE(hasVertex(moved, {0, 0, 0}));
    EXPECT_NE(test_support::joined(moved.info).find("1 of them away"), std::string::npos);
    // The key at frame 0 holds, not the earlier one; a track that starts later holds its first key.
    const Keys early = {{-10, {100, 0, 0}}, {0, {7, 0, 0}}, {10, {50, 0, 0}}}, late = {{10, {7, 0, 0}}, {20, {50, 0, 0}}};
    EXPECT_TRUE(hasVertex(parse(withKeyframer(mesh, node(0, "fold", kRoot, track(0xB020, early)))), {5, 0, 0}));
    EXPECT_TRUE(hasVertex(parse(withKeyframer(mesh, node(0, "fold", kRoot, track(0xB020, late)))), {5, 0, 0}));
    // An object no node names stays where it is stored; two nodes naming one mesh draw it twice.
    const Model other = parse(withKeyframer(mesh, node(0, "another", kRoot, position(7, 0, 0))));
    EXPECT_TRUE(hasVertex(other, {0, 0, 0}));
    EXPECT_NE(test_support::joined(other.warnings).find("1 keyframer node(s) name no object of the file (\"another\")"), std::string::npos);
    const Model twice = parse(withKeyframer(mesh, cat({node(0, "fold", kRoot, position(2, 0, 0)), node(1, "fold", kRoot, position(7, 0, 0))})));
    EXPECT_EQ(twice.triangleCount(), 4u);
    EXPECT_TRUE(hasVertex(twice, {0, 0, 0}) && hasVertex(twice, {5, 0, 0}));
}

TEST(TdsLoader, AParentsRotationComposesWithAChilds) {
    // The parent (a dummy, no mesh) turns 90 degrees about z (x onto y), written -90 as 3D Studio
    // turns clockwise; the child, 1 along the parent's x, turns 90 degrees about x (y onto z).
    const float quarter = 1.5707963f;
    const Bytes nodes = cat({node(0, "$$$DUMMY", kRoot, rotation(-quarter, 0, 0, 1)),
                             node(1, "fold", 0, cat({position(1, 0, 0), rotation(-quarter, 1, 0, 0)}))});
    const Model m = parse(withKeyframer(foldedMesh(0, 0), nodes));
    // parent R_z * (T(1, 0, 0) * R_x * v): (0,1,0) -> (0,0,1) -> (1,0,1) -> (0,1,1)
    EXPECT_TRUE(hasVertex(m, {0, 1, 0}));  // the origin
    EXPECT_TRUE(hasVertex(m, {0, 2, 0}));  // (1,0,0)
    EXPECT_TRUE(hasVertex(m, {0, 1, 1}));  // (0,1,0)
    EXPECT_TRUE(hasVertex(m, {1, 1, 0}));  // (0,0,1): R_x takes it to (0,-1,0), then (1,-1,0), then (1,1,0)
    // A scale track scales in the node's frame, after its rotation.
    const Model scaled = parse(withKeyframer(foldedMesh(0, 0), node(0, "fold", kRoot, cat({rotation(-quarter, 0, 0, 1), track(0xB022, {{0, {2, 1, 1}}})}))));
    EXPECT_TRUE(hasVertex(scaled, {0, 2, 0}));  // (1,0,0) scaled to (2,0,0), turned onto y
}

TEST(TdsLoader, APivotIsWhereTheObjectTurns) {
    // Pivot (1,0,0), a 90 degree turn about z: the vertex at the pivot stays at the node's
    // position, the origin goes to (0,-1,0).
    Bytes pivot;
    for (float v : {1.f, 0.f, 0.f}) putFloat(pivot, v);
    const Model m = parse(withKeyframer(foldedMesh(0, 0), node(0, "fold", kRoot, cat({chunk(0xB013, pivot), rotation(-1.5707963f, 0, 0, 1)}))));
    EXPECT_TRUE(hasVertex(m, {0, 0, 0}));   // (1,0,0), the pivot
    EXPECT_TRUE(hasVertex(m, {0, -1, 0}));  // the origin
    EXPECT_TRUE(hasVertex(m, {-1, -1, 0}));  // (0,1,0) - pivot = (-1,1,0), turned
    // The pivot is the node's own object's: a child is placed in the frame without it.
    const Model child = parse(withKeyframer(foldedMesh(0, 0), cat({node(0, "$$$DUMMY", kRoot, chunk(0xB013, pivot)), node(1, "fold", 0)})));
    EXPECT_TRUE(hasVertex(child, {0, 0, 0}) && hasVertex(child, {1, 0, 0}));
}

TEST(TdsLoader, AChildOfACameraIsPlacedInTheFrameItAimsAt) {
    // A camera at the origin aimed at its target at (1,0,0): it looks down its -z, its y up the
    // world's z. A box 5 before it (its z = -5) stands at x = 5.
    const Bytes camera = cat({node(0, "cam", kRoot, position(0, 0, 0), 0xB003), node(1, "cam", kRoot, position(1, 0, 0), 0xB004),
                              node(2, "fold", 0, position(0, 0, -5))});
    const Model m = parse(withKeyframer(foldedMesh(0, 0), camera));
    EXPECT_TRUE(hasVertex(m, {5, 0, 0}));
    EXPECT_TRUE(hasVertex(m, {5, 0, 1}));   // the child's y, (0,1,0): up
    EXPECT_TRUE(hasVertex(m, {5, -1, 0}));  // its x, (1,0,0): to the camera's right
}

TEST(TdsLoader, ACycleOfParentsOrTooDeepANestingLeavesTheKeyframerUnused) {
    const Bytes mesh = foldedMesh(0, 0);
    const Bytes first = node(0, "fold", 1, position(7, 0, 0));
    const Model cycle = parse(withKeyframer(mesh, cat({first, node(1, "$$$DUMMY", 0)})));
    EXPECT_TRUE(hasVertex(cycle, {0, 0, 0}) && !hasVertex(cycle, {7, 0, 0}));  // where stored
    const std::string said = test_support::joined(cycle.warnings);
    const std::string where = "at byte " + std::to_string(firstNodeAt(mesh) + first.size()) + ": keyframer node \"$$$DUMMY\" is its own ancestor";
    EXPECT_NE(said.find(where), std::string::npos) << said;
    EXPECT_EQ(test_support::joined(cycle.info).find("the keyframer placed"), std::string::npos);
    // A chain of 70 dummies above the object: deeper than the limit (64), said, unused.
    Bytes chain;
    for (std::uint16_t i = 0; i < 70; ++i) chain = cat({chain, node(i, "$$$DUMMY", i == 0 ? kRoot : std::uint16_t(i - 1), position(1, 0, 0))});
    const Model deep = parse(withKeyframer(mesh, cat({chain, node(70, "fold", 69)})));
    EXPECT_TRUE(hasVertex(deep, {0, 0, 0}));
    EXPECT_NE(test_support::joined(deep.warnings).find("is nested 65 deep, over the limit of 64"), std::string::npos) << test_support::joined(deep.warnings);
    // A parent no node has: said, and the node is a root.
    const Model orphan = parse(withKeyframer(mesh, node(0, "fold", 9, position(7, 0, 0))));
    EXPECT_TRUE(hasVertex(orphan, {7, 0, 0}));
    EXPECT_NE(test_support::joined(orphan.warnings).find("1 keyframer node(s) name a parent no node has (\"fold\": 9); placed as roots"),
              std::string::npos);
}

TEST(TdsLoader, ATruncatedTrackIsRefusedWithItsOffset) {
    const Bytes mesh = foldedMesh(0, 0);
    // The node's id (8 bytes) and header (6 + 5 + 6) come before its track, whose keys start 14
    // bytes into the track's data. Two keys claimed, one there:
    const std::size_t keysAt = firstNodeAt(mesh) + 6 + 8 + 17 + 6 + 14;
    Bytes two = position(7, 0, 0);
    two[6 + 10] = 2;
    const std::string counted = refusal(withKeyframer(mesh, node(0, "fold", kRoot, two)));
    EXPECT_NE(counted.find("at byte " + std::to_string(keysAt) + ": a position track's keys: 2 of 18 bytes each, but the chunk holds 18"),
              std::string::npos) << counted;
    // One key whose flags ask for all five spline parameters, which are not there:
    Bytes splined = position(7, 0, 0);
    splined[6 + 14 + 4] = 0x1F;
    const std::string cut = refusal(withKeyframer(mesh, node(0, "fold", kRoot, splined)));
    EXPECT_NE(cut.find("at byte " + std::to_string(keysAt + 6) + ": key 0 of a position track: its spline parameters and values: 8 of 4 bytes "
                       "each, but the chunk holds 12"),
              std::string::npos) << cut;
    // A node with no header, and a NaN in a track.
    EXPECT_NE(refusal(withKeyframer(mesh, chunk(0xB002, {}))).find("a keyframer node (0xB002) with no header"), std::string::npos);
    const std::string nan = refusal(withKeyframer(mesh, node(0, "fold", kRoot, position(NAN, 0, 0))));
    EXPECT_NE(nan.find("a position track: a value that is not a finite number"), std::string::npos) << nan;
}

// Debian's samples: each renders or is refused with its reason.
TEST(TdsLoader, EverySampleOfGlmark2AndAssimpLoadsOrSaysWhy) {
    // The animation samples hold a camera beside their cube: the cube is drawn, the camera ignored and said.
    const std::map<std::string, std::string> refusedFor = {};
    const std::set<std::string> withCameras = {"CameraRollAnim.3ds", "TargetCameraAnim.3ds", "CameraRollAnimWithChildObject.3ds"};
    // What the keyframer does to each sample that has one: RotatingCube's box at frame 0 is turned
    // from where the editor left it (as assimp shows it); every other object lands within 1e-4 of
    // its size of where it is stored, CameraRollAnimWithChildObject's box linked to a camera too.
    const std::map<std::string, std::string> placedBy = {
        {"RotatingCube.3DS", "placed 1 object(s) as at frame 0, 1 of them away"},
        {"cubes_with_alpha.3DS", "placed 5 object(s) as at frame 0, 0 of them away"},
        {"cube_with_specular_texture.3DS", "placed 1 object(s) as at frame 0, 0 of them away"},
        {"cube_with_diffuse_texture.3DS", "placed 1 object(s) as at frame 0, 0 of them away"},
        {"CameraRollAnim.3ds", "placed 1 object(s) as at frame 0, 0 of them away"},
        {"TargetCameraAnim.3ds", "placed 1 object(s) as at frame 0, 0 of them away"},
        {"CameraRollAnimWithChildObject.3ds", "placed 2 object(s) as at frame 0, 0 of them away"},
        {"test1.3ds", "placed 9 object(s) as at frame 0, 0 of them away"}};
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
                glm::vec3 low(INFINITY), high(-INFINITY);
                for (const Primitive& p : m.primitives)
                    for (const glm::vec3& v : p.positions) low = glm::min(low, v), high = glm::max(high, v);
                std::string placed;
                for (const std::string& line : m.info)
                    if (line.find("keyframer") != std::string::npos) placed = "; " + line;
                EXPECT_EQ(test_support::joined(m.warnings).find("keyframer"), std::string::npos) << name << ": " << test_support::joined(m.warnings);
                if (placedBy.count(name)) {
                    EXPECT_NE(placed.find(placedBy.at(name)), std::string::npos) << name << placed;
                } else {
                    EXPECT_EQ(placed, "") << name;
                }
                std::printf("  %s: %zu triangles, %zu primitives, %zu materials, %zu textures, bounds (%g %g %g)-(%g %g %g)%s%s\n", name.c_str(),
                            m.triangleCount(), m.primitives.size(), m.materials.size(), m.textures.size(), low.x, low.y, low.z, high.x, high.y,
                            high.z, m.warnings.empty() ? "" : "; warns", placed.c_str());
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
