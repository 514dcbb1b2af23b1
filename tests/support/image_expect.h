// For image tests: when a comparison fails, keep the actual frame, the expected one and their
// difference as PNGs under GLSERVE_TEST_OUTPUT_DIR (build/<preset>/test-output) and print the paths.
//
//   const Image gl = ...; const Image expected = ...;
//   ImageFailureDump dump("front", gl, expected);  // watches the expectations that follow
//   EXPECT_LE(error, 2.0 / 255);                    // if one of them fails, ~ImageFailureDump writes
//                                                   // <Suite>.<Test>.front.{actual,expected,diff}.png
//
// Needs only model/image.h and codec/; any GL test may adopt it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "model/image.h"

namespace glserve::test_support {

// Colors in [0, 1] (clamped), rows top to bottom, rounded to 8 bits: an expected frame as an Image.
Image imageFromColors(int width, int height, const std::vector<glm::dvec3>& colors);

// |actual - expected| per channel times `gain` (so 1/255 shows as gain/255), clamped; alpha 255.
// Where `mask` is given and false (pixels the comparison ignores), the diff is dimmed to a quarter.
Image diffImage(const Image& actual, const Image& expected, int gain = 32, const std::vector<bool>& mask = {});

struct ImageArtifacts {
    std::filesystem::path actual, expected, diff;
    std::string describe() const;  // "actual: <path>\nexpected: <path>\ndiff: <path>"
};

// Writes the three PNGs as <current Suite>.<current Test>.<label>.{actual,expected,diff}.png in `dir`
// (default GLSERVE_TEST_OUTPUT_DIR), creating it. Throws on an I/O failure.
ImageArtifacts writeImageArtifacts(const std::string& label, const Image& actual, const Image& expected,
                                   const std::vector<bool>& mask = {}, std::filesystem::path dir = {});

// Watches the current test from construction to destruction: if any expectation or assertion failed
// in between, writes the artifacts and prints their paths (to stderr, and as a property in the XML report).
class ImageFailureDump {
public:
    ImageFailureDump(std::string label, const Image& actual, const Image& expected, std::vector<bool> mask = {});
    ~ImageFailureDump();
    ImageFailureDump(const ImageFailureDump&) = delete;
    ImageFailureDump& operator=(const ImageFailureDump&) = delete;

private:
    std::string label_;
    const Image& actual_;
    const Image& expected_;
    std::vector<bool> mask_;
    int firstPart_;
};

}  // namespace glserve::test_support
