#include "openapi_document.h"

#include <stdexcept>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "embedded_docs.h"

namespace glserve {
namespace {

using nlohmann::json;

// A plain scalar as YAML 1.2's core schema reads it: null, a boolean, an
// integer, a float, else a string. A quoted scalar ("420") stays a string.
json scalar(const YAML::Node& node) {
    const std::string& text = node.Scalar();
    if (node.Tag() == "!") return text;  // quoted
    if (text == "null" || text == "~" || text.empty()) return nullptr;
    if (text == "true") return true;
    if (text == "false") return false;
    try {
        std::size_t used = 0;
        const long long integer = std::stoll(text, &used);
        if (used == text.size()) return integer;
        const double number = std::stod(text, &used);
        if (used == text.size()) return number;
    } catch (const std::exception&) {  // not a number: a string
    }
    return text;
}

json toJson(const YAML::Node& node) {
    switch (node.Type()) {
        case YAML::NodeType::Scalar: return scalar(node);
        case YAML::NodeType::Sequence: {
            json out = json::array();
            for (const auto& item : node) out.push_back(toJson(item));
            return out;
        }
        case YAML::NodeType::Map: {
            json out = json::object();
            for (const auto& entry : node) out[entry.first.as<std::string>()] = toJson(entry.second);
            return out;
        }
        case YAML::NodeType::Null:
        case YAML::NodeType::Undefined: return nullptr;
    }
    return nullptr;
}

}  // namespace

const std::string& openApiJson() {
    static const std::string text = [] {
        try {
            return toJson(YAML::Load(std::string(docs::openapi_yaml))).dump();
        } catch (const YAML::Exception& e) {
            throw std::runtime_error(std::string("the embedded docs/openapi.yaml does not parse: ") + e.what());
        }
    }();
    return text;
}

}  // namespace glserve
