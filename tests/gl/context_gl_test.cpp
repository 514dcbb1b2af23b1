// Ownership of EGL and GL resources: displays shared per handle, contexts freed on every path,
// renderers that delete only their own objects, programs that refuse a missing uniform.
#include <gtest/gtest.h>

#include <memory>

#include "model/paper_mesh.h"
#include "model/camera.h"
#include "renderer/renderer.h"

namespace glserve {
namespace {

FrameSpec houseFrame() {
    FrameSpec f;
    f.width = f.height = 64;
    f.msaaSamples = 0;
    f.camera = cameraMatrices(View{}, builtinHouse().bounds, 1.0);
    return f;
}

TEST(ContextGLTest, DroppingOneOpenedDisplayLeavesTheOtherWorking) {
    // EGL returns one handle for both opens; before one owner per handle, the
    // first owner's destructor terminated the display under the second.
    auto first = EglDisplay::open(EglPlatform::Auto);
    Renderer early(first, {&builtinHouse()});
    const Image expected = early.render(houseFrame()).image;
    auto second = EglDisplay::open(EglPlatform::Auto);
    EXPECT_EQ(first->handle(), second->handle());
    second.reset();
    // Released, so that the render must make it current again on the display.
    eglMakeCurrent(first->handle(), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    RenderedFrame again;
    ASSERT_NO_THROW(again = early.render(houseFrame()));
    EXPECT_EQ(again.image, expected);
    first.reset();  // `early` still holds the display

    auto third = EglDisplay::open(EglPlatform::Auto);
    auto fourth = EglDisplay::open(EglPlatform::Auto);
    third.reset();
    std::unique_ptr<Renderer> late;
    ASSERT_NO_THROW(late = std::make_unique<Renderer>(fourth, std::vector<const Model*>{&builtinHouse()}));
    EXPECT_EQ(late->render(houseFrame()).image, expected);
}

TEST(ContextGLTest, TheSiblingDisplayIsAnotherScreenThatDrawsTheSameBytes) {
    auto first = EglDisplay::open(EglPlatform::Auto);
    if (first->platform() != EglPlatform::Surfaceless) GTEST_SKIP() << "a sibling is for Mesa's surfaceless llvmpipe only";
    auto sibling = EglDisplay::openSibling(*first);
    ASSERT_NE(sibling, nullptr) << "Mesa lists no software EGL device";
    EXPECT_NE(sibling->handle(), first->handle());
    EXPECT_EQ(EglDisplay::openSibling(*first), sibling) << "one owner per handle";
    EXPECT_EQ(EglDisplay::openSibling(*sibling), nullptr) << "a sibling has no sibling of its own";
    Renderer a(first, {&builtinHouse()}), b(sibling, {&builtinHouse()});
    EXPECT_EQ(a.context().glRenderer(), b.context().glRenderer());
    FrameSpec f = houseFrame();
    f.msaaSamples = 4;
    EXPECT_EQ(b.render(f).image, a.render(f).image);
}

TEST(ContextGLTest, AContextThatCannotBeMadeCurrentIsDestroyed) {
    auto display = EglDisplay::open(EglPlatform::Auto);
    failNextEglMakeCurrentForTesting();
    EXPECT_THROW(EglContext context(display), GlContextError);
    const EGLContext created = lastCreatedEglContextForTesting();
    ASSERT_NE(created, EGL_NO_CONTEXT);
    EGLint value = 0;
    // EGL answers EGL_BAD_CONTEXT for a context that no longer exists.
    EXPECT_EQ(eglQueryContext(display->handle(), created, EGL_CONTEXT_CLIENT_TYPE, &value), EGL_FALSE)
        << "the context made before makeCurrent failed was leaked";
    EXPECT_EQ(eglGetError(), EGL_BAD_CONTEXT);
}

TEST(ContextGLTest, ARendererDestroyedWhileAnotherIsCurrentDeletesOnlyItsOwnObjects) {
    // Two contexts number their objects alike (1, 2, 3...): A's deletes on B's
    // context would delete B's program, buffers and textures.
    auto display = EglDisplay::open(EglPlatform::Auto);
    auto a = std::make_unique<Renderer>(display, std::vector<const Model*>{&builtinHouse()});
    Renderer b(display, {&builtinHouse()});
    const Image expected = b.render(houseFrame()).image;
    b.context().makeCurrent();
    a.reset();
    EXPECT_EQ(eglGetCurrentContext(), b.context().handle()) << "the context current before is current again";
    RenderedFrame after;
    ASSERT_NO_THROW(after = b.render(houseFrame()));
    EXPECT_EQ(after.image, expected);
}

TEST(ContextGLTest, AProgramWithoutAUniformTheRendererSetsIsRefused) {
    auto display = EglDisplay::open(EglPlatform::Auto);
    EglContext context(display);
    // Every uniform but the lighting ones: the light would silently stay unset.
    const char* vertex = R"(#version 300 es
in vec3 a_position;
in vec3 a_normal;
in vec2 a_texCoord;
uniform mat4 u_modelView;
uniform mat4 u_projection;
uniform mat3 u_normalMatrix;
out vec2 v_texCoord;
void main() {
    v_texCoord = a_texCoord + (u_normalMatrix * a_normal).xy * 0.0;
    gl_Position = u_projection * u_modelView * vec4(a_position, 1.0);
}
)";
    const char* fragment = R"(#version 300 es
precision highp float;
uniform sampler2D u_texture;
in vec2 v_texCoord;
out vec4 o_color;
void main() { o_color = texture(u_texture, v_texCoord); }
)";
    try {
        ShadingProgram program("unlit-test", vertex, fragment);
        FAIL() << "a program without the lighting uniforms was accepted";
    } catch (const gl::GlError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("unlit-test"), std::string::npos) << message;
        EXPECT_NE(message.find("u_lightPosition"), std::string::npos) << message;
        EXPECT_NE(message.find("u_shininess"), std::string::npos) << message;
        EXPECT_EQ(message.find("u_modelView"), std::string::npos) << message;
    }
}

}  // namespace
}  // namespace glserve
