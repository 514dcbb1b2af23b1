// For loader tests: the reason a load is refused, and a model's warnings or log lines as one text to search.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "model/model.h"

namespace glserve::test_support {

// The ModelError that `load()` throws, or "" and a test failure when it loads.
template <class Load>
std::string refusalOf(Load&& load) {
    try {
        load();
    } catch (const ModelError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no ModelError";
    return "";
}

// The lines, each ended by a newline.
inline std::string joined(const std::vector<std::string>& lines) {
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    return out;
}

}  // namespace glserve::test_support
