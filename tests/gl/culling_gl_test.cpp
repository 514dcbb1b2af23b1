// Back faces culled only where none can show: a cube wound both ways, and glTF's doubleSided, against the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "model/paper_mesh.h"
#include "reference/accuracy_views.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"
#include "tests/support/image_expect.h"

namespace glserve {
namespace {

namespace fs = std::filesystem;

struct TempDir {
    fs::path path = fs::temp_directory_path() / ("glserve-culling-" + std::to_string(std::random_device{}()));
    TempDir() { fs::create_directories(path); }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string write(const std::string& name, const std::string& bytes) const {
        std::ofstream(path / name, std::ios::binary) << bytes;
        return (path / name).string();
    }
};

// The 2 x 2 x 2 cube's eight corners and its six faces, counter-clockwise seen from outside.
constexpr float kCorners[8][3] = {{-1, -1, -1}, {1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {-1, 1, 1}, {1, 1, 1}};
constexpr int kFaces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

// As OBJ: welded corners (watertight), smooth normals computed by the loader.
std::string cubeObj(bool inward) {
    std::string obj;
    for (const auto& c : kCorners) obj += "v " + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + "\n";
    for (const auto& f : kFaces) {
        obj += "f";
        for (int k = 0; k < 4; ++k) obj += " " + std::to_string(f[inward ? 3 - k : k] + 1);
        obj += "\n";
    }
    return obj;
}

// As glTF with its buffer beside it: the same triangles, material doubleSided as given.
std::string cubeGltf(const TempDir& dir, bool inward, bool doubleSided) {
    std::string bin(reinterpret_cast<const char*>(kCorners), sizeof kCorners);
    std::vector<std::uint16_t> indices;
    for (const auto& f : kFaces)
        for (int t : {0, 1, 2, 0, 2, 3}) indices.push_back(static_cast<std::uint16_t>(f[t]));
    if (inward)
        for (std::size_t t = 0; t < indices.size(); t += 3) std::swap(indices[t + 1], indices[t + 2]);
    bin.append(reinterpret_cast<const char*>(indices.data()), indices.size() * 2);
    const std::string name = std::string("cube-") + (inward ? "in" : "out") + (doubleSided ? "-double" : "-single");
    dir.write(name + ".bin", bin);
    const nlohmann::json doc = {
        {"asset", {{"version", "2.0"}}},
        {"buffers", {{{"uri", name + ".bin"}, {"byteLength", bin.size()}}}},
        {"bufferViews", {{{"buffer", 0}, {"byteLength", 96}}, {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 72}}}},
        {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 8}, {"type", "VEC3"}, {"min", {-1, -1, -1}}, {"max", {1, 1, 1}}},
                       {{"bufferView", 1}, {"componentType", 5123}, {"count", 36}, {"type", "SCALAR"}}}},
        {"materials", {{{"doubleSided", doubleSided}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.6, 0.4, 1}}}}}}},
        {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"material", 0}}}}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"scenes", {{{"nodes", {0}}}}}};
    return dir.write(name + ".gltf", doc.dump());
}

class CullingGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { display_ = EglDisplay::open(EglPlatform::Auto); }
    static void TearDownTestSuite() { display_.reset(); }

    // GL against the reference at yaw 35, pitch 25, 128 x 128, one sample a pixel.
    static void expectLikeTheReference(const std::string& path, const char* name) {
        const Model model = loadModel(path);
        Renderer renderer(display_, {&model});
        ModelView view{name, {}, false};
        view.view.orientation = fromYawPitchRoll({35.0, 25.0, 0.0});
        view.view.distance = 6.0;
        FrameSpec f = modelAccuracyFrame(model, view, 128, 128);
        f.antialiasing = Antialiasing::Msaa;
        f.msaaSamples = 0;
        const Image gl = renderer.render(f).image;
        const ReferenceFrame reference = renderReference(model, f, 1);
        const Image expected = quantized(reference);
        const test_support::ImageFailureDump dump(name, gl, expected);
        int off = 0;
        for (int y = 0; y < 128; ++y)
            for (int x = 0; x < 128; ++x)
                for (int k = 0; k < 3; ++k)
                    if (std::abs(int(gl.at(x, y)[k]) - int(expected.at(x, y)[k])) > 8) {
                        ++off;
                        break;
                    }
        const auto covered = std::count_if(reference.coverage.begin(), reference.coverage.end(), [](double c) { return c > 0.0; });
        std::printf("%s: %d of 16384 pixels off by more than 8/255 (the cube covers %td)\n", name, off, covered);
        EXPECT_GT(covered, 4000) << "the cube must fill much of the frame for the test to mean anything";
        // The silhouette's pixels may fall either way of a tie; a face drawn wrong is thousands.
        EXPECT_LE(off, 60) << name << ": pixels off by more than 8/255 against the reference";
    }

    static inline std::shared_ptr<EglDisplay> display_;
};

TEST_F(CullingGLTest, AClosedCubeWoundOutwardIsCulledAndDrawnAsTheReference) {
    TempDir dir;
    const std::string path = dir.write("out.obj", cubeObj(false));
    ASSERT_TRUE(loadModel(path).primitives[0].closedOutward);
    expectLikeTheReference(path, "obj-outward");
}

TEST_F(CullingGLTest, AClosedCubeWoundInwardShowsWhatTheReferenceShows) {
    TempDir dir;
    const std::string path = dir.write("in.obj", cubeObj(true));
    ASSERT_FALSE(loadModel(path).primitives[0].closedOutward) << "closed, but its back faces face the eye";
    expectLikeTheReference(path, "obj-inward");
}

TEST_F(CullingGLTest, ADoubleSidedGltfWoundInwardIsNotCulled) {
    TempDir dir;
    expectLikeTheReference(cubeGltf(dir, true, true), "gltf-inward-double-sided");
}

TEST_F(CullingGLTest, ASingleSidedGltfIsCulledInGlAndInTheReference) {
    TempDir dir;
    expectLikeTheReference(cubeGltf(dir, true, false), "gltf-inward-single-sided");
    expectLikeTheReference(cubeGltf(dir, false, false), "gltf-outward-single-sided");
}

}  // namespace
}  // namespace glserve
