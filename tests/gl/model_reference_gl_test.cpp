// Loaded models on the GL against the double-precision CPU reference: the accuracy claim of issue 10, item 9.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include "model/model_build.h"
#include "model/paper_mesh.h"
#include "codec/image_decode.h"
#include "reference/accuracy_views.h"
#include "reference/frame_error.h"
#include "reference/reference_renderer.h"
#include "renderer/renderer.h"
#include "testing/shape_gen.h"
#include "tests/support/image_expect.h"

namespace glserve {
namespace {

const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";
const std::string kBox = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf";
const std::string kEngine = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
const std::string kStl = "/usr/share/assimp/models/STL/";
const std::string kPly = "/usr/share/assimp/models/PLY/";

Model load(const std::string& path) {
    ModelLoadOptions options;
    options.decodeImage = textureImageDecoder();
    return loadModel(path, options);
}

// A renderer per model, so that FrameSpec::model is 0 for each, as modelAccuracyFrame gives.
class ModelReferenceGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        bunny_ = std::make_unique<Model>(load(kBunny));
        box_ = std::make_unique<Model>(load(kBox));
        engine_ = std::make_unique<Model>(load(kEngine));
        display_ = EglDisplay::open(EglPlatform::Auto);
    }
    static void TearDownTestSuite() {
        display_.reset();
        bunny_.reset();
        box_.reset();
        engine_.reset();
    }

    // The accuracy claim at every view: interior max |error| <= 2/255 and PSNR >= 45 dB, no MSAA, bilinear.
    // `crackShare`: the share of interior pixels that may be off by more than 2/255 where the file's
    // surface has cracks (edges of one face, or of three) that the reference counts as one surface:
    // a pinhole there is open or shut as each rasterizer snaps. One such pixel off by 114/255 among
    // 4,731 costs the PSNR 15 dB, so these files are held to 40 dB instead of 45.
    // `drawn` (default: the model itself) is what the GL draws, against the reference of `model`,
    // its interior within `maxInterior` where the file has no cracks.
    static void expectAccurate(const Model& model, int minInteriorPixels, double crackShare = 0.0,
                               const Model* drawn = nullptr, double maxInterior = 2.0 / 255) {
        Renderer renderer(display_, {drawn ? drawn : &model});
        const int side = 256;
        const std::vector<ModelView> views = modelAccuracyViews(model.bounds, side, side);
        ASSERT_GE(views.size(), 10u);
        for (const ModelView& view : views) {
            FrameSpec f = modelAccuracyFrame(model, view, side, side);
            f.filter = TextureFilter::Bilinear;
            const Image gl = renderer.render(f).image;
            const ReferenceFrame single = renderReference(model, f, 1);
            const FrameError e = compareWithReference(gl, single, single);
            // On a failure: build/<preset>/test-output/ModelReferenceGLTest.<test>.<view>.{actual,expected,diff}.png
            const Image expected = test_support::imageFromColors(single.width, single.height, single.color);
            const test_support::ImageFailureDump dump(view.name, gl, expected);
            const std::string line = (drawn ? drawn->name + " against " : "") + model.name + " " + view.name + (view.overrideMaterial ? " (specular material)" : "") +
                                     ": interior " + describe(e.interior) + "; edge " + describe(e.edge);
            std::printf("%s\n", line.c_str());  // the measured figures, for docs/accuracy.md
            SCOPED_TRACE(line);
            EXPECT_GE(e.interior.pixels, static_cast<std::size_t>(minInteriorPixels));
            if (e.interior.pixels > 0) {
                if (crackShare == 0.0) {
                    EXPECT_LE(e.interior.maxAbs, maxInterior + 1e-9);
                } else {
                    EXPECT_LE(e.interior.over2, crackShare);
                }
                EXPECT_GE(e.interior.psnrDb, crackShare == 0.0 ? 45.0 : 40.0);
            }
        }
    }

    static inline std::unique_ptr<Model> bunny_, box_, engine_;
    static inline std::shared_ptr<EglDisplay> display_;
};

TEST_F(ModelReferenceGLTest, BunnyMatchesTheReferenceOverEveryView) {
    // 69,666 triangles, normals computed at load (smooth), white, its own (MTL-less) material or a specular one.
    expectAccurate(*bunny_, 1000);
}

TEST_F(ModelReferenceGLTest, TexturedGltfBoxMatchesTheReferenceOverEveryView) {
    // The base color texture through the same float mip chain, glTF's v flipped at load.
    expectAccurate(*box_, 1000);
}

TEST_F(ModelReferenceGLTest, EngineGlbMatchesTheReferenceOverEveryView) {
    // 121,496 triangles once 82 nodes instance 29 meshes, 115 primitives, 34 materials with
    // highlights from their roughness: node transforms and per-primitive materials, as loaded.
    // Many small parts and seams: the far view keeps about 440 interior pixels.
    expectAccurate(*engine_, 300);
}

#ifdef GLSERVE_GLTFPACK
// gltfpack's copy of `source` written with `flags` as build/<preset>/test-output/packed/`out`;
// the copy must list `extension` (so that the test cannot pass on a plain file).
Model packed(const std::string& source, const std::string& flags, const std::string& out, const std::string& extension) {
    const std::filesystem::path dir = std::filesystem::path(GLSERVE_TEST_OUTPUT_DIR) / "packed";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / out).string();
    const std::string command = "'" + std::string(GLSERVE_NODE) + "' '" + GLSERVE_GLTFPACK + "' -i '" + source + "' -o '" + path + "' " + flags + " > '" +
                                path + ".log' 2>&1";
    if (std::system(command.c_str()) != 0) throw std::runtime_error("failed: " + command);
    std::ifstream file(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    if (bytes.find("\"" + extension + "\"") == std::string::npos)
        throw std::runtime_error(path + " does not use " + extension);
    return load(path);
}
#endif

TEST_F(ModelReferenceGLTest, PackedGltfCopiesMatchTheOriginalsReference) {
#ifndef GLSERVE_GLTFPACK
    GTEST_SKIP() << "configured without the npm tools (GLSERVE_BROWSER_TESTS=OFF), so without gltfpack";
#else
    // What gltfpack writes, drawn by the GL against the double-precision reference of the file it
    // came from. EXT_meshopt_compression alone (-c -noq: floats, every byte decoded as written):
    const Model meshopt = packed(kBunny, "-c -noq", "bunny-meshopt.glb", "EXT_meshopt_compression");
    expectAccurate(*bunny_, 1000, 0.0, &meshopt);
    // KHR_mesh_quantization alone, 16 bits (the node's scale and offset dequantize the positions):
    const Model quantized = packed(kBunny, "-vp 16 -vn 16 -vt 16", "bunny-quantized.glb", "KHR_mesh_quantization");
    expectAccurate(*bunny_, 1000, 0.0, &quantized);
    // Both, and -cc's octahedral filter on the normals, quantized texture coordinates mapped back by
    // KHR_texture_transform (the box), 82 nodes of 29 meshes merged into fewer (the engine). The
    // box's 16-bit texture coordinates move its texel reads: its GL frames differ from the
    // original's by up to 2/255 (measured), which adds to the original's 0.65/255 at yaw90.
    const Model box = packed(kBox, "-cc -vp 16 -vn 16 -vt 16", "box-packed.glb", "OCTAHEDRAL");
    expectAccurate(*box_, 1000, 0.0, &box, 3.0 / 255);
    const Model engine = packed(kEngine, "-cc -vp 16 -vn 16 -vt 16", "engine-packed.glb", "OCTAHEDRAL");
    expectAccurate(*engine_, 300, 0.0, &engine);
#endif
}

// A white quad cut out by its texture's alpha (alphaMode MASK), 1 in front of a red quad: leaves on
// a branch, as a tree's foliage textures are. The alpha is 0 outside discs in cells of 16 texels
// (56% of the texels) and a ramp across the texture inside them; with baseColorFactor.a 0.8 and
// cutoff 0.3 the cut falls where the ramp is 0.375, so a test that ignored either (or took 0.5)
// would move it across whole interior pixels.
Model maskedQuads() {
    Model m;
    m.name = "masked quads";
    const auto quad = [&](float z, std::uint32_t material) {
        Primitive& p = m.primitives.emplace_back();
        p.positions = {{-1, -1, z}, {1, -1, z}, {1, 1, z}, {-1, 1, z}};
        p.normals.assign(4, {0, 0, 1});
        p.texCoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        p.indices = {0, 1, 2, 0, 2, 3};
        p.material = material;
    };
    quad(0.5f, 0);
    quad(-0.5f, 1);
    PhongMaterial leaves;
    leaves.name = "leaves";
    leaves.specular = glm::dvec3(0.3);
    leaves.shininess = 16;
    leaves.baseTexture = 0;
    leaves.alpha = PhongMaterial::Alpha::Mask;
    leaves.alphaCutoff = 0.3;
    leaves.baseAlpha = 0.8;
    PhongMaterial red;
    red.name = "red";
    red.ambient = red.diffuse = glm::dvec3(0.8, 0.2, 0.2);
    m.materials = {leaves, red};
    Image texture(64, 64, 4);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            std::uint8_t* t = &texture.pixels[static_cast<std::size_t>(y * 64 + x) * 4];
            const int dx = x % 16 - 8, dy = y % 16 - 8;
            t[0] = t[1] = t[2] = 255;
            t[3] = dx * dx + dy * dy < 36 ? static_cast<std::uint8_t>(x * 255 / 63) : 0;
        }
    m.textures.push_back({"alpha discs", texture});
    detail::finishModel(m, ModelLimits{});
    return m;
}

TEST_F(ModelReferenceGLTest, AnAlphaMaskedQuadMatchesTheReferenceOverEveryView) {
    const Model quads = maskedQuads();
    expectAccurate(quads, 1000);
    // What the cut-out leaves: from the front, the red quad shows through the transparent share
    // of the white one, shaded either way; the same quads drawn opaque show no red at all.
    const auto redShare = [&](const Model& model, Shading shading = Shading::Phong) {
        Renderer renderer(display_, {&model});
        FrameSpec f = modelAccuracyFrame(model, modelAccuracyViews(model.bounds, 256, 256).front(), 256, 256);
        f.shading = shading;
        const Image gl = renderer.render(f).image;
        std::size_t red = 0, white = 0;
        for (int y = 0; y < gl.height; ++y)
            for (int x = 0; x < gl.width; ++x) {
                const std::uint8_t* p = gl.at(x, y);
                if (p[0] > 2 * p[1] + 20) ++red;
                else if (p[0] > 100 && std::abs(p[0] - p[1]) < 10) ++white;
            }
        return double(red) / double(red + white);
    };
    EXPECT_GT(redShare(quads), 0.3);
    EXPECT_GT(redShare(quads, Shading::Gouraud), 0.3);
    Model opaque = quads;
    opaque.materials[0].alpha = PhongMaterial::Alpha::Opaque;
    EXPECT_EQ(redShare(opaque), 0.0);
}

TEST_F(ModelReferenceGLTest, StlSamplesMatchTheReferenceOverEveryView) {
    // Welded and split at the crease: a CAD export (3DSMaxExport, 2,000 triangles of thin parts
    // whose creases leave few pixels away from an edge: 12 at the far view), a figure (Wuson)
    // and an open surface (sphereWithHole).
    expectAccurate(load(kStl + "3DSMaxExport.STL"), 10);
    // Wuson.stl has 412 edges of one face once welded (cracks the exporter left, where the back
    // shows through by a pixel or not, as each rasterizer snaps): 2 of 2,662 interior pixels at
    // the front view are 3.9/255 off there.
    expectAccurate(load(kStl + "Wuson.stl"), 500, 0.002);
    expectAccurate(load(kStl + "sphereWithHole.stl"), 1000);
}

TEST_F(ModelReferenceGLTest, TdsSamplesMatchTheReferenceOverEveryView) {
    // Smoothing groups onto normals (glmark2's horse and cat), materials with highlights and
    // textures found without regard to case (assimp's test1.3ds).
    // glmark2's files give no smoothing groups: smoothed within the crease angle. The horse has 24
    // edges of three faces and the cat 330 of one (cracks in the files): a few pinholes each.
    expectAccurate(load("/usr/share/glmark2/models/horse.3ds"), 300, 0.0005);
    expectAccurate(load("/usr/share/glmark2/models/cat.3ds"), 500, 0.0005);
    expectAccurate(load("/usr/share/assimp/models/3DS/test1.3ds"), 1000);
}

TEST_F(ModelReferenceGLTest, PlySamplesMatchTheReferenceOverEveryView) {
    // ASCII, flat-shaded: a vertex per face corner with its face's normal, so every triangle is a
    // surface of its own and only pixels inside one triangle count as interior (none at the far view).
    expectAccurate(load(kPly + "Wuson.ply"), 0);
    expectAccurate(load(kPly + "cube_binary.ply"), 1000);
}

TEST_F(ModelReferenceGLTest, VertexColoursMatchTheReferenceOverEveryView) {
    // A sphere whose vertex colours run with its position: the tint of the ambient and diffuse
    // terms, interpolated per fragment (Phong) and per vertex (Gouraud), on both paths.
    Model sphere = sphereModel(4);
    for (Primitive& p : sphere.primitives) {
        p.colors.clear();
        for (const glm::vec3& v : p.positions) p.colors.push_back(glm::vec3(0.5f) + 0.5f * glm::normalize(v));
    }
    expectAccurate(sphere, 1000);
}

}  // namespace
}  // namespace glserve
