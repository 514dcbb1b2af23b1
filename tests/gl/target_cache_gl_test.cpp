// Render targets kept per shape: switching quality reallocates nothing and changes no byte.
#include <gtest/gtest.h>

#include <memory>

#include "model/paper_mesh.h"
#include "model/camera.h"
#include "renderer/renderer.h"
#include "renderer/target_cache.h"

namespace glserve {
namespace {

FrameSpec houseFrame(int size, int samples) {
    FrameSpec f;
    f.width = f.height = size;
    f.msaaSamples = samples;
    f.camera = cameraMatrices(View{}, builtinHouse().bounds, 1.0);
    return f;
}

TEST(TargetCacheGLTest, AlternatingQualitiesAfterWarmUpAllocatesNothing) {
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), {&builtinHouse()});
    const long warm = renderer.targetAllocations();
    // The default frame without anti-aliasing, with gpaa (the request's
    // default and the page's rest frame) and with MSAA 4 is warm from the constructor.
    for (int i = 0; i < 9; ++i) {
        FrameSpec f = houseFrame(512, i % 3 == 2 ? 4 : 0);
        if (i % 3 == 1) f.antialiasing = Antialiasing::Gpaa;
        renderer.render(f);
    }
    EXPECT_EQ(renderer.targetAllocations(), warm);
}

TEST(TargetCacheGLTest, ASwitchBackGivesTheSameBytes) {
    Renderer renderer(EglDisplay::open(EglPlatform::Auto), {&builtinHouse()});
    const Image first = renderer.render(houseFrame(200, 4)).image;
    renderer.render(houseFrame(200, 0));
    renderer.render(houseFrame(120, 2));
    const long before = renderer.targetAllocations();
    const Image again = renderer.render(houseFrame(200, 4)).image;
    EXPECT_EQ(renderer.targetAllocations(), before);
    EXPECT_TRUE(first == again);
}

TEST(TargetCacheGLTest, EvictsTheLeastRecentlyUsedBeyondItsCount) {
    Renderer keepContext(EglDisplay::open(EglPlatform::Auto), {&builtinHouse()});  // a current context
    TargetCache cache(2);
    cache.acquire(64, 64, 0, false);
    cache.acquire(64, 64, 4, false);
    cache.acquire(64, 64, 0, false);  // hit: now the most recent
    cache.acquire(32, 32, 0, false);  // evicts 64x64x4
    EXPECT_EQ(cache.size(), 2u);
    EXPECT_EQ(cache.allocations(), 3);
    cache.acquire(64, 64, 0, false);
    EXPECT_EQ(cache.allocations(), 3);
    cache.acquire(64, 64, 4, false);
    EXPECT_EQ(cache.allocations(), 4);
}

TEST(TargetCacheGLTest, KeepsNoMoreThanItsByteBudgetBesideTheTargetInUse) {
    Renderer keepContext(EglDisplay::open(EglPlatform::Auto), {&builtinHouse()});
    // 256x256 without MSAA is 512 KiB (8 bytes a pixel); a 1 MiB budget keeps two beside the newest.
    TargetCache cache(8, std::size_t{1} << 20);
    for (int i = 0; i < 5; ++i) cache.acquire(256, 256 - i, 0, false);
    EXPECT_EQ(cache.size(), 3u);
    // 8 MiB: over the budget alone, still served; the budget counts only the others.
    OffscreenTarget& big = cache.acquire(1024, 1024, 0, false);
    EXPECT_EQ(big.width(), 1024);
    EXPECT_EQ(cache.size(), 3u);
    TargetCache tight(8, std::size_t{256} << 10);  // 256 KiB: nothing fits beside the newest
    tight.acquire(256, 256, 0, false);
    tight.acquire(255, 256, 0, false);
    EXPECT_EQ(tight.size(), 1u);
}

}  // namespace
}  // namespace glserve
