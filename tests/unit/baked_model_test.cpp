// The baked model: model_codec's bytes round-trip every field and are the same on every bake; the file's checksum, version and build are checked; the cache re-bakes when a source changes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "codec/image_decode.h"
#include "model/model.h"
#include "model/model_codec.h"
#include "store/bake_cache.h"
#include "store/baked_file.h"
#include "store/durable_file.h"

namespace glserve {
namespace {

namespace fs = std::filesystem;

const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";
const std::string kBox = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";

ModelLoadOptions withTextures() {
    ModelLoadOptions options;
    options.decodeImage = textureImageDecoder();
    return options;
}

const Model& box() {
    static const Model model = loadModel(kBox, withTextures());
    return model;
}

// A folder of its own under the test output, removed after.
struct TempFolder {
    fs::path path = fs::path(GLSERVE_TEST_OUTPUT_DIR) / ("baked-" + std::to_string(::getpid()) + "-" +
                                                        std::to_string(std::random_device{}()));
    TempFolder() { fs::create_directories(path); }
    ~TempFolder() { fs::remove_all(path); }
};

void write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

TEST(ModelCodec, TheBunnyBakesToTheSameBytesTwiceAndRoundTripsEveryField) {
    const Model first = loadModel(kBunny);
    const Model second = loadModel(kBunny);  // a bake of its own: LOD, normal maps, clusters, edges, BVH again
    const auto bytes = encodeModel(first);
    ASSERT_EQ(bytes, encodeModel(second)) << "the same file baked twice gave different bytes";

    const Model decoded = decodeModel(bytes, "bunny");
    EXPECT_EQ(encodeModel(decoded), bytes);
    ASSERT_EQ(decoded.primitives.size(), first.primitives.size());
    const Primitive& a = first.primitives[0];
    const Primitive& b = decoded.primitives[0];
    EXPECT_EQ(a.indices, b.indices);
    ASSERT_EQ(a.lods.size(), b.lods.size());
    ASSERT_GT(a.lods.size(), 3u);
    std::size_t maps = 0, levelClusters = 0;
    for (std::size_t k = 0; k < a.lods.size(); ++k) {
        EXPECT_EQ(a.lods[k].indices, b.lods[k].indices);
        EXPECT_EQ(a.lods[k].error, b.lods[k].error);
        ASSERT_EQ(a.lods[k].clusters.size(), b.lods[k].clusters.size());
        for (std::size_t c = 0; c < a.lods[k].clusters.size(); ++c)
            EXPECT_EQ(std::memcmp(&a.lods[k].clusters[c], &b.lods[k].clusters[c], sizeof(Cluster)), 0);
        levelClusters += a.lods[k].clusters.size();
        ASSERT_EQ(bool(a.lods[k].normalMap), bool(b.lods[k].normalMap));
        if (a.lods[k].normalMap) {
            ++maps;
            EXPECT_EQ(a.lods[k].normalMap->texels, b.lods[k].normalMap->texels);
        }
    }
    EXPECT_GT(maps, 0u);
    EXPECT_GT(levelClusters, 0u);
    EXPECT_EQ(a.clusters.size(), b.clusters.size());
    ASSERT_TRUE(b.edges);
    EXPECT_EQ(a.edges->edgeCount(), b.edges->edgeCount());
    EXPECT_EQ(first.contentHash, decoded.contentHash);
    EXPECT_EQ(first.autoGpaa, decoded.autoGpaa);
    EXPECT_EQ(first.surface.nodeCount(), decoded.surface.nodeCount());
    for (const glm::dvec3 p : {glm::dvec3(0, 0, 3), glm::dvec3(0.3, -0.2, 0.1), glm::dvec3(-2, 1, 0)})
        EXPECT_EQ(first.surface.distance(p), decoded.surface.distance(p));
}

TEST(ModelCodec, TexturesAndMaterialsRoundTrip) {
    const Model decoded = decodeModel(encodeModel(box()), "box");
    ASSERT_EQ(decoded.textures.size(), 1u);
    EXPECT_TRUE(decoded.textures[0].image == box().textures[0].image);
    ASSERT_EQ(decoded.materials.size(), box().materials.size());
    EXPECT_EQ(decoded.materials[0].baseTexture, box().materials[0].baseTexture);
    EXPECT_EQ(decoded.materials[0].specular, box().materials[0].specular);
    // The alpha test, and the content hash that follows it.
    Model masked = box();
    masked.materials[0].alpha = PhongMaterial::Alpha::Mask;
    masked.materials[0].alphaCutoff = 0.3;
    masked.materials[0].baseAlpha = 0.9;
    const Model back = decodeModel(encodeModel(masked), "box");
    EXPECT_EQ(back.materials[0].alpha, PhongMaterial::Alpha::Mask);
    EXPECT_EQ(back.materials[0].alphaCutoff, 0.3);
    EXPECT_EQ(back.materials[0].baseAlpha, 0.9);
}

TEST(ModelCodec, EveryTruncationIsRefused) {
    const auto bytes = encodeModel(box());
    for (std::size_t cut = 0; cut < bytes.size(); cut += cut < 4096 ? 1 : 997) {
        const std::span<const std::uint8_t> part(bytes.data(), cut);
        EXPECT_THROW(decodeModel(part, "box"), ModelError) << "cut at " << cut;
    }
}

TEST(ModelCodec, RandomByteChangesAreRefusedOrDecodeNeverPastTheirArrays) {
    const auto bytes = encodeModel(box());
    std::mt19937 random(7);
    int refused = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        auto damaged = bytes;
        damaged[random() % damaged.size()] ^= static_cast<std::uint8_t>(1u << (random() % 8));
        try {
            decodeModel(damaged, "box");  // a texel or a coordinate changed: still a drawable model
        } catch (const ModelError&) {
            ++refused;
        }
    }
    EXPECT_GT(refused, 0);
}

// Each damage a checksum would miss on a hostile store is refused by the decoder, by name.
TEST(ModelCodec, IndicesThatLeaveTheirArraysAreRefusedByName) {
    const auto refusal = [](const Model& m) {
        try {
            decodeModel(encodeModel(m), "damaged");
        } catch (const ModelError& e) {
            return std::string(e.what());
        }
        return std::string("decoded");
    };
    {
        Model m = box();
        m.primitives[0].indices[4] = static_cast<std::uint32_t>(m.primitives[0].positions.size());
        EXPECT_NE(refusal(m).find("names a vertex that does not exist"), std::string::npos) << refusal(m);
    }
    {
        Model m = box();
        m.primitives[0].material = 9;
        EXPECT_NE(refusal(m).find("names a material that does not exist"), std::string::npos) << refusal(m);
    }
    {
        Model m = box();
        m.materials[0].baseTexture = 3;
        EXPECT_NE(refusal(m).find("names a texture that does not exist"), std::string::npos) << refusal(m);
    }
    {
        Model m = box();
        m.textures[0].image.pixels.pop_back();
        EXPECT_NE(refusal(m).find("size does not match its texels"), std::string::npos) << refusal(m);
    }
    {
        Model m = box();
        m.primitives[0].positions[0].x = std::numeric_limits<float>::quiet_NaN();
        EXPECT_NE(refusal(m).find("not finite"), std::string::npos) << refusal(m);
    }
}

TEST(BakedFile, RoundTripsWithItsSources) {
    const std::vector<BakedSource> sources{{"box.glb", std::string(64, 'a')}, {"missing.png", "absent"}};
    const auto bytes = bakedFileBytes(box(), sources, "build-1");
    const BakedModel baked = parseBakedFile(bytes, "build-1", "box.bake");
    ASSERT_EQ(baked.sources.size(), 2u);
    EXPECT_EQ(baked.sources[1].name, "missing.png");
    EXPECT_EQ(baked.sources[1].sha256, "absent");
    EXPECT_EQ(encodeModel(baked.model), encodeModel(box()));
}

TEST(BakedFile, AChangedByteFailsTheChecksum) {
    auto bytes = bakedFileBytes(box(), {}, "build-1");
    bytes[bytes.size() / 2] ^= 0x10;
    try {
        parseBakedFile(bytes, "build-1", "box.bake");
        FAIL() << "a damaged file was read";
    } catch (const BakedFileError& e) {
        EXPECT_FALSE(e.stale);
        EXPECT_NE(std::string(e.what()).find("SHA-256 does not match"), std::string::npos) << e.what();
    }
}

TEST(BakedFile, AnotherBuildOrVersionIsStaleAndAShortFileDamaged) {
    auto bytes = bakedFileBytes(box(), {}, "build-1");
    try {
        parseBakedFile(bytes, "build-2", "box.bake");
        FAIL();
    } catch (const BakedFileError& e) {
        EXPECT_TRUE(e.stale) << e.what();
        EXPECT_NE(std::string(e.what()).find("baked by build build-1, this is build-2"), std::string::npos) << e.what();
    }
    auto otherVersion = bytes;
    otherVersion[8] = static_cast<std::uint8_t>(kBakedFormatVersion + 1);
    try {
        parseBakedFile(otherVersion, "build-1", "box.bake");
        FAIL();
    } catch (const BakedFileError& e) {
        EXPECT_TRUE(e.stale) << e.what();
    }
    bytes.resize(bytes.size() - 1);
    try {
        parseBakedFile(bytes, "build-1", "box.bake");
        FAIL();
    } catch (const BakedFileError& e) {
        EXPECT_FALSE(e.stale) << e.what();
    }
}

// An OBJ and its MTL: the cache must notice the MTL changing, and a missing one appearing.
const char* kTriangleObj = "mtllib tri.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

TEST(BakeCache, ASecondLoadReadsTheBakedFileUntilASourceChanges) {
    TempFolder folder;
    write(folder.path / "tri.obj", kTriangleObj);
    write(folder.path / "tri.mtl", "newmtl red\nKd 1 0 0\n");
    const BakeCache cache((folder.path / "cache").string(), "build-1");
    const std::string obj = (folder.path / "tri.obj").string();

    const auto first = cache.load(obj, {});
    EXPECT_FALSE(first.fromCache);
    EXPECT_EQ(first.why, "no baked file yet");
    const auto second = cache.load(obj, {});
    EXPECT_TRUE(second.fromCache) << second.why;
    EXPECT_EQ(encodeModel(second.model), encodeModel(first.model));
    EXPECT_EQ(second.model.materials[0].diffuse, glm::dvec3(1, 0, 0));

    write(folder.path / "tri.mtl", "newmtl red\nKd 0 1 0\n");
    const auto third = cache.load(obj, {});
    EXPECT_FALSE(third.fromCache);
    EXPECT_NE(third.why.find("tri.mtl has changed"), std::string::npos) << third.why;
    EXPECT_EQ(third.model.materials[0].diffuse, glm::dvec3(0, 1, 0));
    EXPECT_TRUE(cache.load(obj, {}).fromCache);

    // Another build's cache entry is stale; a damaged one is re-baked too.
    const BakeCache otherBuild((folder.path / "cache").string(), "build-2");
    const auto stale = otherBuild.load(obj, {});
    EXPECT_FALSE(stale.fromCache);
    EXPECT_NE(stale.why.find("stale"), std::string::npos) << stale.why;
    for (const auto& entry : fs::directory_iterator(folder.path / "cache")) {
        std::fstream f(entry.path(), std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(fs::file_size(entry.path()) - 5));
        f.put('\x55');
    }
    const auto damaged = otherBuild.load(obj, {});
    EXPECT_FALSE(damaged.fromCache);
    EXPECT_NE(damaged.why.find("damaged"), std::string::npos) << damaged.why;
}

TEST(BakeCache, AFileThatWasMissingAndAppearsIsBakedAgain) {
    TempFolder folder;
    write(folder.path / "tri.obj", kTriangleObj);  // tri.mtl not there: white, with a warning
    const BakeCache cache((folder.path / "cache").string(), "build-1");
    const std::string obj = (folder.path / "tri.obj").string();
    EXPECT_FALSE(cache.load(obj, {}).fromCache);
    EXPECT_TRUE(cache.load(obj, {}).fromCache);
    write(folder.path / "tri.mtl", "newmtl red\nKd 1 0 0\n");
    const auto after = cache.load(obj, {});
    EXPECT_FALSE(after.fromCache);
    EXPECT_NE(after.why.find("tri.mtl has appeared"), std::string::npos) << after.why;
}

}  // namespace
}  // namespace glserve
