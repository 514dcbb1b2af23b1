// Loaded models (Debian's samples) drawn on the real GL: uploaded once per context, textured the right way up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>

#include "model/paper_mesh.h"
#include "codec/image_decode.h"
#include "codec/png_codec.h"
#include "model/camera.h"
#include "renderer/renderer.h"

namespace glserve {
namespace {

const std::string kBox = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf";
const std::string kBunny = "/usr/share/glmark2/models/bunny.obj";
const std::string kSpider = "/usr/share/assimp/models/OBJ/spider.obj";

Model load(const std::string& path) {
    ModelLoadOptions options;
    options.decodeImage = textureImageDecoder();
    return loadModel(path, options);
}

class ModelRenderGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        models_ = {load(kBox), load(kBunny), load(kSpider)};
        display_ = EglDisplay::open(EglPlatform::Auto);
        renderer_ = std::make_unique<Renderer>(display_, std::vector<const Model*>{&models_[0], &models_[1], &models_[2]});
    }
    static void TearDownTestSuite() {
        renderer_.reset();
        display_.reset();
        models_.clear();
    }

    // Model `index` framed by its bounding sphere, seen from the front.
    static FrameSpec frame(int index, const View& base = View{}, int side = 256) {
        const Bounds& b = models_[static_cast<std::size_t>(index)].bounds;
        View view = base;
        view.distance = b.radius() / std::sin(glm::radians(view.fovDegrees) / 2) * 1.05;
        FrameSpec f;
        f.width = f.height = side;
        f.model = index;
        f.camera = cameraMatrices(view, b, 1.0);
        return f;
    }

    Image render(const FrameSpec& f, const std::string& name) {
        Image image = renderer_->render(f).image;
        outputs_.emplace_back(name, image);
        return image;
    }

    void TearDown() override {
        if (!HasFailure()) return;
        const std::filesystem::path dir = std::filesystem::path(GLSERVE_TEST_OUTPUT_DIR);
        std::filesystem::create_directories(dir);
        for (const auto& [name, image] : outputs_) {
            const auto path = dir / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
                                     name + ".png");
            std::ofstream(path, std::ios::binary) << encodePng(image);
            std::cerr << "wrote the actual frame to " << path << "\n";
        }
    }

    static double coverage(const Image& image, const FrameSpec& f) {
        std::size_t covered = 0;
        const glm::ivec3 bg = glm::ivec3(glm::round(f.background * 255.0));
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                const std::uint8_t* p = image.at(x, y);
                if (std::abs(p[0] - bg.r) + std::abs(p[1] - bg.g) + std::abs(p[2] - bg.b) > 3) ++covered;
            }
        return double(covered) / (double(image.width) * image.height);
    }

    static inline std::vector<Model> models_;
    static inline std::shared_ptr<EglDisplay> display_;
    static inline std::unique_ptr<Renderer> renderer_;
    std::vector<std::pair<std::string, Image>> outputs_;
};

TEST_F(ModelRenderGLTest, TheBunnyFillsItsFramedView) {
    const FrameSpec f = frame(1);
    const Image image = render(f, "bunny");
    const double c = coverage(image, f);
    EXPECT_GT(c, 0.15) << "the bunny, framed by its sphere, covers a good part of the frame";
    EXPECT_LT(c, 0.9);
    const std::uint8_t* centre = image.at(f.width / 2, f.height / 2);
    EXPECT_GT(centre[0], 30) << "lit, not black";
    // The same frame twice: the same bytes.
    EXPECT_EQ(renderer_->render(f).image, image);
}

TEST_F(ModelRenderGLTest, TheBoxShowsItsTextureTheRightWayUp) {
    // Ambient light only, Ka = 1: each pixel is its texel, so the middle of the
    // front face (z = +0.5, facing the eye) must be the texture at that face's
    // middle texture coordinate.
    FrameSpec f = frame(0);
    f.light.ambient = glm::dvec3(1.0);
    f.light.diffuse = f.light.specular = glm::dvec3(0.0);
    f.material = Material{glm::dvec3(1.0), glm::dvec3(0.0), glm::dvec3(0.0), 0.0};
    f.filter = TextureFilter::Nearest;
    const Image image = render(f, "box");
    const Model& box = models_[0];
    const Primitive& p = box.primitives[0];
    const Image& texture = box.textures[0].image;  // row 0 at t = 0
    // Four points of the front face, off its middle so that a flip in u or v shows.
    for (const glm::dvec2 at : {glm::dvec2(-0.3, -0.3), glm::dvec2(0.3, -0.2), glm::dvec2(-0.2, 0.3), glm::dvec2(0.25, 0.3)}) {
        // The texture coordinate there: barycentric in the front-face triangle that holds it.
        std::optional<glm::dvec2> uv;
        for (std::size_t t = 0; t < p.indices.size(); t += 3) {
            const glm::dvec3 a(p.positions[p.indices[t]]), b(p.positions[p.indices[t + 1]]), c(p.positions[p.indices[t + 2]]);
            if (std::abs(a.z - 0.5) > 1e-6 || std::abs(b.z - 0.5) > 1e-6 || std::abs(c.z - 0.5) > 1e-6) continue;
            const double d = (b.y - c.y) * (a.x - c.x) + (c.x - b.x) * (a.y - c.y);
            const double wa = ((b.y - c.y) * (at.x - c.x) + (c.x - b.x) * (at.y - c.y)) / d;
            const double wb = ((c.y - a.y) * (at.x - c.x) + (a.x - c.x) * (at.y - c.y)) / d;
            const double wc = 1 - wa - wb;
            if (wa < 0 || wb < 0 || wc < 0) continue;
            uv = glm::fract(wa * glm::dvec2(p.texCoords[p.indices[t]]) + wb * glm::dvec2(p.texCoords[p.indices[t + 1]]) +
                            wc * glm::dvec2(p.texCoords[p.indices[t + 2]]));  // the box's run past 1: GL_REPEAT
        }
        ASSERT_TRUE(uv) << "no front-face triangle holds " << at.x << "," << at.y;
        const glm::dvec4 clip = f.camera.projection * f.camera.modelView * glm::dvec4(at, 0.5, 1.0);
        const int px = int((clip.x / clip.w * 0.5 + 0.5) * f.width), py = int((0.5 - clip.y / clip.w * 0.5) * f.height);
        const std::uint8_t* pixel = image.at(px, py);
        // The texels around that coordinate (nearest sampling may pick a neighbour at a boundary).
        bool matched = false;
        for (int dy : {-1, 0, 1})
            for (int dx : {-1, 0, 1}) {
                const int x = std::clamp(int(uv->x * texture.width) + dx, 0, texture.width - 1);
                const int y = std::clamp(int(uv->y * texture.height) + dy, 0, texture.height - 1);
                const std::uint8_t* texel = texture.at(x, y);
                matched = matched || (std::abs(texel[0] - pixel[0]) <= 1 && std::abs(texel[1] - pixel[1]) <= 1 &&
                                      std::abs(texel[2] - pixel[2]) <= 1);
            }
        EXPECT_TRUE(matched) << "pixel (" << px << ", " << py << ") is " << int(pixel[0]) << "," << int(pixel[1]) << ","
                             << int(pixel[2]) << ", the texture at uv " << uv->x << "," << uv->y << " differs";
    }
    // Independently of our conventions: the Cesium logo stands upright on the
    // sample's front face, sky above (blue), hills below (green).
    auto pixelAt = [&](double x, double y) {
        const glm::dvec4 clip = f.camera.projection * f.camera.modelView * glm::dvec4(x, y, 0.5, 1.0);
        return image.at(int((clip.x / clip.w * 0.5 + 0.5) * f.width), int((0.5 - clip.y / clip.w * 0.5) * f.height));
    };
    const std::uint8_t* sky = pixelAt(0.1, 0.3);
    const std::uint8_t* hill = pixelAt(-0.1, -0.3);
    EXPECT_GT(sky[2], sky[1] + 20) << "blue above: " << int(sky[0]) << "," << int(sky[1]) << "," << int(sky[2]);
    EXPECT_GT(hill[1], hill[2] + 20) << "green below: " << int(hill[0]) << "," << int(hill[1]) << "," << int(hill[2]);
    // And the whole face is not one colour: the logo is there.
    std::set<int> colours;
    for (int y = f.height / 2 - 20; y < f.height / 2 + 20; ++y)
        for (int x = f.width / 2 - 20; x < f.width / 2 + 20; ++x) colours.insert(image.at(x, y)[0] << 16 | image.at(x, y)[1] << 8 | image.at(x, y)[2]);
    EXPECT_GT(colours.size(), 2u);
}

TEST_F(ModelRenderGLTest, TextureAndMaterialChoicesChangeTheFrame) {
    FrameSpec own = frame(2, View{fromYawPitchRoll({30, 20, 0})});
    const Image textured = render(own, "spider_own");
    FrameSpec none = own;
    none.texture = TextureName::None;
    const Image plain = render(none, "spider_none");
    FrameSpec brick = none;
    brick.texture = TextureName::Brick;
    const Image bricked = render(brick, "spider_brick");
    FrameSpec red = own;
    red.material = Material{};
    red.material->diffuse = glm::dvec3(1, 0, 0);
    red.material->ambient = glm::dvec3(1, 0, 0);
    const Image reddened = render(red, "spider_red");
    EXPECT_FALSE(textured == plain);
    EXPECT_FALSE(plain == bricked);
    EXPECT_FALSE(textured == reddened);
    EXPECT_GT(coverage(textured, own), 0.05);
}

// A primitive whose texture is the white one draws with the untextured
// programs (BaseTexture::White), which skip the sample: the same bytes as the
// bunny given texture coordinates and a texture of its own that is all white,
// which the sampling programs draw. Phong with and without a normal-mapped
// level, and Gouraud.
TEST_F(ModelRenderGLTest, AnUntexturedModelDrawsTheBytesOfAWhiteTexture) {
    const Model& bunny = models_[1];
    Model whiteTextured = bunny;
    Image white(4, 4, 4);
    std::fill(white.pixels.begin(), white.pixels.end(), std::uint8_t{255});
    whiteTextured.textures.push_back({"all white", white});
    for (PhongMaterial& m : whiteTextured.materials) m.baseTexture = static_cast<int>(whiteTextured.textures.size()) - 1;
    for (Primitive& p : whiteTextured.primitives) p.texCoords.assign(p.positions.size(), glm::vec2(0.3f, 0.6f));
    Renderer renderer(display_, {&bunny, &whiteTextured});
    int mappedLevel = -1;
    for (std::size_t k = 0; k < bunny.primitives[0].lods.size(); ++k)
        if (bunny.primitives[0].lods[k].normalMap) mappedLevel = static_cast<int>(k) + 1;
    ASSERT_GT(mappedLevel, 0) << "the bunny has a normal-mapped level";
    for (const Shading shading : {Shading::Phong, Shading::Gouraud})
        for (const int level : {0, mappedLevel}) {
            FrameSpec f = frame(1, View{fromYawPitchRoll({30, 15, 0})});
            f.shading = shading;
            f.lod.level = level;
            f.model = 0;
            const std::string name = std::string(shadingString(shading)) + "_level" + std::to_string(level);
            const RenderedFrame plain = renderer.render(f);
            f.model = 1;
            const RenderedFrame sampled = renderer.render(f);
            outputs_.emplace_back(name + "_untextured", plain.image);
            outputs_.emplace_back(name + "_white_texture", sampled.image);
            EXPECT_EQ(plain.draw.untextured, 1) << name << ": the untextured program";
            EXPECT_EQ(sampled.draw.untextured, 0) << name << ": the texture sampled";
            if (shading == Shading::Phong && level > 0) {
                EXPECT_EQ(plain.draw.normalMapped, 1) << name;
                EXPECT_EQ(sampled.draw.normalMapped, 1) << name;
            }
            EXPECT_GT(coverage(plain.image, f), 0.15) << name;
            EXPECT_TRUE(plain.image == sampled.image) << name << ": the same bytes";
        }
}

TEST_F(ModelRenderGLTest, AModelIndexThatIsNotLoadedIsARenderError) {
    FrameSpec f = frame(0);
    f.model = 3;
    try {
        renderer_->render(f);
        ADD_FAILURE() << "no RenderError";
    } catch (const RenderError& e) {
        EXPECT_EQ(e.field, "model");
    }
}

}  // namespace
}  // namespace glserve
