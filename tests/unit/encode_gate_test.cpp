#include "server/encode_gate.h"

#include <gtest/gtest.h>

#include "server/api_json.h"

namespace glserve {
namespace {

RenderRequest request(const char* json) { return parseRenderRequest(json, RequestPolicy{}); }

TEST(EncodeGate, TheDefaultFrameIsCheapAndLevelNineAtFullSizeIsHeavy) {
    const EncodeGate gate(1, 100);
    EXPECT_FALSE(gate.isHeavy(request("{}")));
    EXPECT_FALSE(gate.isHeavy(request(R"({"width": 2048, "height": 2048})")));  // fast engine: ~10 ms
    EXPECT_FALSE(gate.isHeavy(request(R"({"format": "jpeg", "width": 2048, "height": 2048})")));
    EXPECT_TRUE(gate.isHeavy(request(R"({"width": 2048, "height": 2048, "png": {"level": 9, "filter": "all"}})")));
    EXPECT_TRUE(gate.isHeavy(request(R"({"width": 2048, "height": 2048, "png": {"level": 6}})")));
    // 300 ms/MP x 2 (all filters) x 0.26 MP = 157 ms: heavy even at the default size.
    EXPECT_TRUE(gate.isHeavy(request(R"({"png": {"level": 9, "filter": "all"}})")));
}

TEST(EncodeGate, HeavySlotsAreCountedAndGivenBack) {
    EncodeGate gate(2, 100);
    const RenderRequest heavy = request(R"({"width": 2048, "height": 2048, "png": {"level": 9}})");
    {
        auto a = gate.admit(heavy);
        auto b = gate.admit(heavy);
        ASSERT_TRUE(a && b);
        EXPECT_EQ(gate.heavyInUse(), 2);
        EXPECT_FALSE(gate.admit(heavy)) << "a third heavy encode got a slot of two";
        EXPECT_TRUE(gate.admit(request("{}"))) << "a cheap encode was refused while the heavy slots were full";
        EncodeGate::Ticket moved = std::move(*a);
        EXPECT_EQ(gate.heavyInUse(), 2) << "moving a ticket must not free its slot";
    }
    EXPECT_EQ(gate.heavyInUse(), 0);
    EXPECT_TRUE(gate.admit(heavy));
}

}  // namespace
}  // namespace glserve
