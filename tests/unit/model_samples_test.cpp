// The loaders on Debian's sample models (glmark2-data, assimp-testmodels): the good ones load with
// their known counts, each of the hostile set is refused with a clear line or loads repaired and says so.
#include <algorithm>
#include <gtest/gtest.h>

#include <filesystem>

#include "codec/image_decode.h"
#include "model/model.h"

namespace glserve {
namespace {

const std::string kAssimp = "/usr/share/assimp/models/";
const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";

// The samples come from Debian packages that scripts/setup.sh installs; their
// absence is a broken set-up, not a reason to pass.
std::string sample(const std::string& path) {
    if (!std::filesystem::exists(path))
        ADD_FAILURE() << path << " is missing: apt-get install assimp-testmodels glmark2-data (scripts/setup.sh does)";
    return path;
}

ModelLoadOptions withCodecs() {
    ModelLoadOptions o;
    o.decodeImage = textureImageDecoder();
    return o;
}

// The error of loading `path`, or "" (and a failure) when it loads.
std::string refusal(const std::string& path) {
    try {
        const Model m = loadModel(sample(path), withCodecs());
        ADD_FAILURE() << path << " loaded (" << m.triangleCount() << " triangles); a refusal was expected";
    } catch (const ModelError& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
        EXPECT_EQ(message.rfind(path, 0), 0u) << "the message starts with the file: " << message;
        return message;
    }
    return "";
}

bool hasWarning(const Model& m, std::string_view part) {
    for (const auto& w : m.warnings)
        if (w.find(part) != std::string::npos) return true;
    return false;
}

std::string allWarnings(const Model& m) {
    std::string out;
    for (const auto& w : m.warnings) out += w + "\n";
    return out;
}

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

// ---------------------------------------------------------------- the good samples

TEST(ModelSamples, BunnyLoadsWithComputedNormals) {
    const Model m = loadModel(sample(kBunny), withCodecs());
    EXPECT_EQ(m.vertexCount(), 34835u);
    EXPECT_EQ(m.triangleCount(), 69666u);
    EXPECT_EQ(m.primitives.size(), 1u);
    EXPECT_TRUE(m.primitives[0].texCoords.empty());
    EXPECT_TRUE(hasWarning(m, "without normals; computed area-weighted")) << allWarnings(m);
    for (const auto& n : m.primitives[0].normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
    EXPECT_NEAR(m.bounds.min.x, -1.0, 1e-6);
    EXPECT_NEAR(m.bounds.max.x, 1.0, 1e-6);
}

TEST(ModelSamples, BoxTexturedIsTheSameModelAsGltfGlbAndEmbedded) {
    const Model gltf = loadModel(sample(kAssimp + "glTF2/BoxTextured-glTF/BoxTextured.gltf"), withCodecs());
    EXPECT_EQ(gltf.primitives.size(), 1u);
    EXPECT_EQ(gltf.triangleCount(), 12u);
    EXPECT_EQ(gltf.vertexCount(), 24u);
    ASSERT_EQ(gltf.textures.size(), 1u);
    EXPECT_EQ(gltf.textures[0].image.width, 211);
    EXPECT_EQ(gltf.textures[0].image.height, 211);
    ASSERT_EQ(gltf.materials.size(), 1u);
    EXPECT_EQ(gltf.materials[0].baseTexture, 0);
    EXPECT_EQ(gltf.materials[0].specular, glm::dvec3(0.0));  // roughness defaults to 1
    EXPECT_NEAR(gltf.bounds.min.y, -0.5, 1e-6);
    EXPECT_NEAR(gltf.bounds.max.z, 0.5, 1e-6);
    EXPECT_TRUE(gltf.warnings.empty()) << allWarnings(gltf);
    const Model glb = loadModel(sample(kAssimp + "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"), withCodecs());
    const Model embedded = loadModel(sample(kAssimp + "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf"), withCodecs());
    // Three containers, one model: geometry, material and texels hash alike.
    EXPECT_EQ(glb.contentHash, gltf.contentHash);
    EXPECT_EQ(embedded.contentHash, gltf.contentHash);
}

TEST(ModelSamples, TwoCylinderEngineFlattensItsNodes) {
    const Model m = loadModel(sample(kAssimp + "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"), withCodecs());
    // 29 meshes drawn by 82 nodes: 115 primitives once instanced, 121,496
    // triangles (75,730 counting each mesh once), 34 materials; joined by
    // material (model/merge_primitives.h), one primitive each.
    EXPECT_EQ(m.primitives.size(), 34u);
    EXPECT_TRUE(std::find(m.info.begin(), m.info.end(), "115 primitives joined into 34 by material (one draw and one simplification each)") != m.info.end());
    EXPECT_EQ(m.triangleCount(), 121496u);
    EXPECT_EQ(m.vertexCount(), 84657u);
    EXPECT_EQ(m.materials.size(), 34u);
    EXPECT_TRUE(m.textures.empty());
    EXPECT_TRUE(hasWarning(m, "ignored (glserve draws static Phong triangles): cameras")) << allWarnings(m);
    EXPECT_NEAR(m.bounds.max.x, 371.692, 1e-3);
}

TEST(ModelSamples, SpiderLoadsItsMtlAndJpegTextures) {
    const Model m = loadModel(sample(kAssimp + "OBJ/spider.obj"), withCodecs());
    EXPECT_EQ(m.triangleCount(), 1368u);
    EXPECT_EQ(m.primitives.size(), 4u);  // four of spider.mtl's five materials are used
    ASSERT_EQ(m.materials.size(), 4u);
    EXPECT_EQ(m.textures.size(), 4u);
    for (const PhongMaterial& mat : m.materials) {
        EXPECT_GE(mat.baseTexture, 0) << mat.name;
        EXPECT_EQ(mat.ambient, glm::dvec3(0.2)) << mat.name;
    }
    EXPECT_EQ(m.materials[0].name, "HLeibTex");  // in the order of first use
    EXPECT_EQ(m.materials[0].diffuse, glm::dvec3(0.690196, 0.639216, 0.615686));
    for (const ModelTexture& t : m.textures) EXPECT_GT(t.image.width, 0) << t.source;
    for (const Primitive& p : m.primitives) EXPECT_EQ(p.texCoords.size(), p.positions.size());
    EXPECT_TRUE(hasWarning(m, "32 normal(s) zero or not finite")) << allWarnings(m);
}

TEST(ModelSamples, WusonLoads) {
    const Model m = loadModel(sample(kAssimp + "OBJ/WusonOBJ.obj"), withCodecs());
    EXPECT_EQ(m.triangleCount(), 3732u);
}

// ---------------------------------------------------------------- the hostile set

TEST(HostileModels, BoxWithInfinitesIsRefused) {
    EXPECT_HAS(refusal(kAssimp + "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb"),
               "primitive 0: position of vertex 0 is not a finite number");
}

TEST(HostileModels, IndexOutOfRangeIsRefused) {
    EXPECT_HAS(refusal(kAssimp + "glTF2/IndexOutOfRange/IndexOutOfRange.gltf"),
               "accessor 0 (indices of mesh 0 primitive 0): element 0 is 255, out of range (24 vertices)");
    EXPECT_HAS(refusal(kAssimp + "glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf"), "is 65535, out of range (24 vertices)");
}

TEST(HostileModels, RecursiveNodesAreRefused) {
    EXPECT_HAS(refusal(kAssimp + "glTF2/RecursiveNodes/RecursiveNodes.gltf"),
               "scene 0 lists node 0 as a root, but it is a child of node 1");
}

TEST(HostileModels, IncorrectVertexArraysAreRefused) {
    EXPECT_HAS(refusal(kAssimp + "glTF2/IncorrectVertexArrays/Cube.gltf"),
               "accessor 7 (indices of mesh 5 primitive 0): count 35 is not a multiple of 3");
}

TEST(HostileModels, MissingBinIsRefused) {
    EXPECT_HAS(refusal(kAssimp + "glTF2/MissingBin/BoxTextured.gltf"), "file \"BoxTextured0.bin\" cannot be read");
}

TEST(HostileModels, SchemaFailuresAreRefused) {
    // "scene": "hello"; its buffer is missing from the package's folder too, which is what stops it.
    EXPECT_HAS(refusal(kAssimp + "glTF2/SchemaFailures/sceneWrongType.gltf"), "\"BoxTextured0.bin\" cannot be read");
}

TEST(HostileModels, WrongTypesAreRefusedOrLoadWithoutWhatWasWrong) {
    EXPECT_HAS(refusal(kAssimp + "glTF2/wrongTypes/badArray.gltf"),
               "no triangles to draw (skipped: mesh 0: no primitives (\"primitives\" missing or not an array))");
    // A wrong name, number, string or extension: tinygltf drops the value,
    // the box loads; a wrong material object or texture index leaves it untextured.
    for (const char* name : {"badExtension", "badNumber", "badString", "badObject", "badUint"}) {
        const Model m = loadModel(sample(kAssimp + "glTF2/wrongTypes/" + name + ".gltf"), withCodecs());
        EXPECT_EQ(m.triangleCount(), 12u) << name;
    }
}

TEST(HostileModels, BoxBadNormalsLoadsRepairedAndSaysSo) {
    const Model m = loadModel(sample(kAssimp + "glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb"), withCodecs());
    EXPECT_EQ(m.triangleCount(), 12u);
    EXPECT_TRUE(hasWarning(m, "4 normal(s) zero or not finite; replaced")) << allWarnings(m);
    EXPECT_TRUE(hasWarning(m, "4 normal(s) not of unit length; normalized")) << allWarnings(m);
    for (const auto& n : m.primitives[0].normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
}

TEST(HostileModels, NoRootNodeIsRefused) {
    EXPECT_HAS(refusal(kAssimp + "glTF2/TestNoRootNode/NoScene.gltf"), "no scenes and no nodes: nothing to draw");
    EXPECT_HAS(refusal(kAssimp + "glTF2/TestNoRootNode/SceneWithoutNodes.gltf"), "scene 0 has no nodes: nothing to draw");
}

TEST(HostileModels, DracoIsRefusedNamingDraco) {
    // Its accessors have no bufferView: tinygltf would trip over the first one; the reason is Draco.
    EXPECT_HAS(refusal(kAssimp + "glTF2/draco/2CylinderEngine.gltf"), "its meshes are Draco-compressed (KHR_draco_mesh_compression)");
}

TEST(HostileModels, BoxLongLineLoadsWithItsRepeatedCornersDropped) {
    const Model m = loadModel(sample(kAssimp + "OBJ/box_longline.obj"), withCodecs());
    EXPECT_EQ(m.vertexCount(), 8u);
    EXPECT_TRUE(hasWarning(m, "466 triangle(s) with a repeated corner dropped")) << allWarnings(m);
    EXPECT_TRUE(hasWarning(m, "usemtl names no material of its mtllib: \"Defauli\"")) << allWarnings(m);
}

TEST(HostileModels, NumberFormatsAreReadStrictly) {
    EXPECT_HAS(refusal(kAssimp + "OBJ/number_formats.obj"), "number_formats.obj: line 11: \"3.1+e2\" is not a number");
}

TEST(HostileModels, PointCloudsAreRefused) {
    EXPECT_HAS(refusal(kAssimp + "OBJ/point_cloud.obj"), "no triangles to draw (the file has no faces)");
    EXPECT_HAS(refusal(kAssimp + "OBJ/testpoints.obj"), "no triangles to draw (the file has only points or lines)");
}

}  // namespace
}  // namespace glserve
