#include "image_expect.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "codec/png_codec.h"

namespace glserve::test_support {
namespace {

std::string safeName(std::string s) {
    for (char& c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
    return s;
}

std::string currentTestName() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return info ? std::string(info->test_suite_name()) + "." + info->name() : "no-test";
}

int failedPartsFrom(int first) {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    if (!info) return 0;
    const ::testing::TestResult* result = info->result();
    int failed = 0;
    for (int i = first; i < result->total_part_count(); ++i) failed += result->GetTestPartResult(i).failed();
    return failed;
}

int partCount() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return info ? info->result()->total_part_count() : 0;
}

void writeFile(const std::filesystem::path& path, const Image& image) {
    std::ofstream out(path, std::ios::binary);
    out << encodePng(image);
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

Image imageFromColors(int width, int height, const std::vector<glm::dvec3>& colors) {
    if (colors.size() != static_cast<std::size_t>(width) * height)
        throw std::invalid_argument("imageFromColors(): the colors are not width * height");
    Image image(width, height, 4);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const glm::dvec3 c = glm::clamp(colors[static_cast<std::size_t>(y) * width + x], 0.0, 1.0);
            std::uint8_t* p = image.at(x, y);
            for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(c[k] * 255.0));
            p[3] = 255;
        }
    return image;
}

Image diffImage(const Image& actual, const Image& expected, int gain, const std::vector<bool>& mask) {
    const int w = std::min(actual.width, expected.width), h = std::min(actual.height, expected.height);
    Image diff(w, h, 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool counted = mask.empty() || mask[static_cast<std::size_t>(y) * w + x];
            std::uint8_t* d = diff.at(x, y);
            for (int k = 0; k < 3; ++k) {
                const int e = std::abs(int(actual.at(x, y)[k]) - int(expected.at(x, y)[k])) * gain;
                d[k] = static_cast<std::uint8_t>(std::min(255, counted ? e : e / 4));
            }
            d[3] = 255;
        }
    return diff;
}

std::string ImageArtifacts::describe() const {
    return "actual: " + actual.string() + "\nexpected: " + expected.string() + "\ndiff: " + diff.string();
}

ImageArtifacts writeImageArtifacts(const std::string& label, const Image& actual, const Image& expected,
                                   const std::vector<bool>& mask, std::filesystem::path dir) {
    if (dir.empty()) dir = GLSERVE_TEST_OUTPUT_DIR;
    std::filesystem::create_directories(dir);
    const std::string stem = safeName(currentTestName() + "." + label);
    ImageArtifacts out{dir / (stem + ".actual.png"), dir / (stem + ".expected.png"), dir / (stem + ".diff.png")};
    writeFile(out.actual, actual);
    writeFile(out.expected, expected);
    writeFile(out.diff, diffImage(actual, expected, 32, mask));
    return out;
}

ImageFailureDump::ImageFailureDump(std::string label, const Image& actual, const Image& expected, std::vector<bool> mask)
    : label_(std::move(label)), actual_(actual), expected_(expected), mask_(std::move(mask)), firstPart_(partCount()) {}

ImageFailureDump::~ImageFailureDump() {
    if (failedPartsFrom(firstPart_) == 0) return;
    try {
        const std::string paths = writeImageArtifacts(label_, actual_, expected_, mask_).describe();
        std::cerr << "image comparison failed (" << label_ << "), wrote:\n" << paths << "\n";
        ::testing::Test::RecordProperty("image_artifacts_" + safeName(label_), paths);
    } catch (const std::exception& e) {
        std::cerr << "image comparison failed (" << label_ << "), and writing its images failed too: " << e.what() << "\n";
    }
}

}  // namespace glserve::test_support
