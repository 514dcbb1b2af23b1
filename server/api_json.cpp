#include "api_json.h"

#include <cmath>
#include <initializer_list>
#include <limits>

#include <nlohmann/json.hpp>

namespace glserve {
namespace {

using nlohmann::json;

// Reads one JSON object's fields, each by its dotted path, and checks that no
// other field is present.
class ObjectReader {
public:
    ObjectReader(const json& object, std::string path) : object_(object), path_(std::move(path)) {
        if (!object_.is_object())
            throw RequestError((path_.empty() ? std::string("the request") : path_) + " must be a JSON object", path_);
    }

    void allowOnly(std::initializer_list<std::string_view> known) const {
        for (const auto& [key, value] : object_.items()) {
            bool ok = false;
            for (auto k : known) ok = ok || key == k;
            if (!ok) {
                std::string list;
                for (auto k : known) list += (list.empty() ? "" : ", ") + std::string(k);
                throw RequestError("unknown field \"" + fieldPath(key) + "\" (known here: " + list + ")", fieldPath(key));
            }
        }
    }

    const json* find(std::string_view key) const {
        auto it = object_.find(key);
        return it == object_.end() ? nullptr : &*it;
    }
    bool has(std::string_view key) const { return find(key) != nullptr; }
    std::string fieldPath(std::string_view key) const {
        return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
    }

    void number(std::string_view key, double& out, double lo, double hi) const {
        if (const json* v = find(key)) out = readNumber(*v, fieldPath(key), lo, hi);
    }
    void integer(std::string_view key, int& out, int lo, int hi) const {
        if (const json* v = find(key)) {
            const double d = readNumber(*v, fieldPath(key), lo, hi);
            if (d != std::floor(d)) throw RequestError(fieldPath(key) + " must be a whole number", fieldPath(key));
            out = static_cast<int>(d);
        }
    }
    template <int N>
    void vector(std::string_view key, glm::vec<N, double>& out, double lo, double hi) const {
        const json* v = find(key);
        if (!v) return;
        const std::string path = fieldPath(key);
        if (!v->is_array() || v->size() != N)
            throw RequestError(path + " must be an array of " + std::to_string(N) + " numbers", path);
        for (int i = 0; i < N; ++i) out[i] = readNumber((*v)[i], path + "[" + std::to_string(i) + "]", lo, hi);
    }
    std::string string(std::string_view key) const {
        const json* v = find(key);
        if (!v->is_string()) throw RequestError(fieldPath(key) + " must be a string", fieldPath(key));
        return v->get<std::string>();
    }
    ObjectReader child(std::string_view key) const { return ObjectReader(*find(key), fieldPath(key)); }

    static double readNumber(const json& v, const std::string& path, double lo, double hi) {
        if (!v.is_number()) throw RequestError(path + " must be a number", path);
        const double d = v.get<double>();
        if (!std::isfinite(d)) throw RequestError(path + " must be a finite number", path);
        if (d < lo || d > hi)
            throw RequestError(path + " = " + json(d).dump() + " is out of range [" + json(lo).dump() + ", " +
                                   json(hi).dump() + "]",
                               path);
        return d;
    }

private:
    const json& object_;
    std::string path_;
};

constexpr double kColorMax = 100.0;         // light and material colors: HDR is fine, absurd is not
constexpr double kPositionMax = 1e30;       // light position: far but finite in float
constexpr double kDragMax = 1e15;           // pixels; angles are reduced modulo 360
constexpr double kAngleMax = 1e12;          // degrees
constexpr double kLengthMax = 1e6;          // distance, offset, zoom, pan
constexpr double kMaxPixelError = 1e6;      // lod.max_pixel_error: past any frame's size, the coarsest level
constexpr int kMaxLodLevel = 64;            // lod.level: more than any chain holds (a primitive draws its coarsest)

void readView(const ObjectReader& r, View& view) {
    r.allowOnly({"orientation", "yaw", "pitch", "roll", "distance", "fov", "offset"});
    const bool hasAngles = r.has("yaw") || r.has("pitch") || r.has("roll");
    if (r.has("orientation") && hasAngles)
        throw RequestError("give view.orientation or view.yaw/pitch/roll, not both", r.fieldPath("orientation"));
    if (r.has("orientation")) {
        glm::dvec4 q(0.0);
        r.vector<4>("orientation", q, -kLengthMax, kLengthMax);
        const Quat quat{q[0], q[1], q[2], q[3]};
        if (!(norm(quat) > 1e-9))
            throw RequestError("view.orientation is a zero quaternion; send a unit quaternion (w, x, y, z) such as [1, 0, 0, 0]",
                               r.fieldPath("orientation"));
        view.orientation = normalized(quat);
    }
    if (hasAngles) {
        YawPitchRoll angles;
        r.number("yaw", angles.yaw, -kAngleMax, kAngleMax);
        r.number("pitch", angles.pitch, -kAngleMax, kAngleMax);
        r.number("roll", angles.roll, -kAngleMax, kAngleMax);
        view.orientation = fromYawPitchRoll(angles);
    }
    // Distance is clamped to the model's range later; here only sanity.
    r.number("distance", view.distance, 1e-6, kLengthMax);
    r.number("fov", view.fovDegrees, 1.0, 170.0);
    r.vector<2>("offset", view.offset, -kLengthMax, kLengthMax);
}

void readDrag(const ObjectReader& r, double& dx, double& dy, double limit) {
    r.allowOnly({"dx", "dy"});
    r.number("dx", dx, -limit, limit);
    r.number("dy", dy, -limit, limit);
}

void readLight(const ObjectReader& r, Light& light) {
    r.allowOnly({"position", "ambient", "diffuse", "specular"});
    r.vector<3>("position", light.position, -kPositionMax, kPositionMax);
    r.vector<3>("ambient", light.ambient, 0.0, kColorMax);
    r.vector<3>("diffuse", light.diffuse, 0.0, kColorMax);
    r.vector<3>("specular", light.specular, 0.0, kColorMax);
}

void readMaterial(const ObjectReader& r, Material& material) {
    r.allowOnly({"ambient", "diffuse", "specular", "shininess"});
    r.vector<3>("ambient", material.ambient, 0.0, kColorMax);
    r.vector<3>("diffuse", material.diffuse, 0.0, kColorMax);
    r.vector<3>("specular", material.specular, 0.0, kColorMax);
    r.number("shininess", material.shininess, 0.0, 10000.0);
}

void readPng(const ObjectReader& r, PngOptions& png) {
    r.allowOnly({"level", "filter"});
    r.integer("level", png.level, 0, 9);
    if (r.has("filter")) {
        const auto filter = parsePngFilter(r.string("filter"));
        if (!filter) throw RequestError("png.filter must be one of none, sub, up, avg, paeth, all", r.fieldPath("filter"));
        png.filter = *filter;
    }
}

// `lod`: a bound on the projected error, or one level forced; both at once could disagree.
void readLod(const ObjectReader& r, LodSettings& lod) {
    r.allowOnly({"max_pixel_error", "level"});
    if (r.has("max_pixel_error") && r.has("level"))
        throw RequestError("give lod.max_pixel_error or lod.level, not both (lod.level 0 is full detail)", r.fieldPath("level"));
    r.number("max_pixel_error", lod.maxPixelError, 0.0, kMaxPixelError);
    r.integer("level", lod.level, 0, kMaxLodLevel);
}

template <typename Enum>
Enum readName(const ObjectReader& r, std::string_view key, std::optional<Enum> (*parse)(std::string_view),
              const char* choices) {
    const auto value = parse(r.string(key));
    if (!value) throw RequestError(std::string(key) + " must be one of " + choices, std::string(key));
    return *value;
}

std::optional<FrameFormat> parseFrameFormat(std::string_view name) {
    if (name == "png") return FrameFormat::Png;
    if (name == "jpeg") return FrameFormat::Jpeg;
    return std::nullopt;
}

// `format`, and JPEG's `quality` and `subsampling`, which mean nothing to a
// PNG: given with one, they are a mistake worth saying.
void readFormat(const ObjectReader& r, RenderRequest& request) {
    if (r.has("format")) request.format = readName(r, "format", parseFrameFormat, "png, jpeg");
    for (const char* key : {"quality", "subsampling"})
        if (r.has(key) && request.format != FrameFormat::Jpeg)
            throw RequestError(std::string(key) + " applies to \"format\": \"jpeg\" only", key);
    r.integer("quality", request.jpeg.quality, 1, 100);
    if (const json* v = r.find("subsampling")) {
        // "420" in JSON; a query's subsampling=420 arrives as a number.
        const auto s = v->is_number_integer() ? parseChromaSubsampling(std::to_string(v->get<long long>()))
                       : v->is_string()       ? parseChromaSubsampling(v->get<std::string>())
                                              : std::nullopt;
        if (!s) throw RequestError("subsampling must be \"420\" or \"444\"", "subsampling");
        request.jpeg.subsampling = *s;
    }
    if (request.format == FrameFormat::Jpeg && r.has("png"))
        throw RequestError("png options apply to \"format\": \"png\" only", "png");
}

std::optional<TextureFilter> parseSampling(std::string_view name) {
    if (name == "nearest") return TextureFilter::Nearest;
    if (name == "bilinear") return TextureFilter::Bilinear;
    if (name == "trilinear") return TextureFilter::Trilinear;
    return std::nullopt;
}

std::optional<int> parseMsaa(int samples) {
    if (samples == 0 || samples == 1 || samples == 2 || samples == 4) return samples;
    return std::nullopt;
}

// "1,2,3" -> [1,2,3]; "12" -> 12; "brick" -> "brick". The schema then checks types.
json queryValue(const std::string& text) {
    auto asNumber = [](const std::string& s) -> std::optional<double> {
        if (s.empty() || s.size() > 400) return std::nullopt;
        std::size_t used = 0;
        try {
            const double d = std::stod(s, &used);
            if (used == s.size()) return d;
        } catch (const std::exception&) {  // not a number, or out of double's range
        }
        return std::nullopt;
    };
    if (text.find(',') != std::string::npos) {
        json array = json::array();
        std::size_t start = 0;
        while (true) {
            const auto comma = text.find(',', start);
            const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            const auto number = asNumber(part);
            if (number) array.push_back(*number);
            else array.push_back(part);
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
        return array;
    }
    if (const auto number = asNumber(text)) {
        if (*number == std::floor(*number) && std::abs(*number) < 1e15) return static_cast<long long>(*number);
        return *number;
    }
    return text;
}

}  // namespace

RenderRequest parseRenderRequest(std::string_view body, const RequestPolicy& policy) {
    json parsed;
    try {
        parsed = body.empty() ? json::object() : json::parse(body);
    } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e400
        throw RequestError(std::string("malformed JSON: ") + e.what(), "");
    }
    return renderRequestFromJson(parsed, policy);
}

RenderRequest renderRequestFromJson(const json& body, const RequestPolicy& policy) {
    const ObjectReader r(body, "");
    r.allowOnly({"width", "height", "model", "view", "rotate", "pan", "zoom", "light", "material", "texture", "shading",
                 "sampling", "msaa", "aa", "background", "lod", "png", "format", "quality", "subsampling"});
    RenderRequest request;
    request.png = policy.png;
    r.integer("width", request.width, 1, policy.maxSide);
    r.integer("height", request.height, 1, policy.maxSide);
    if (static_cast<long long>(request.width) * request.height > policy.maxPixels)
        throw RequestError("frame of " + std::to_string(request.width) + "x" + std::to_string(request.height) +
                               " pixels exceeds the limit of " + std::to_string(policy.maxPixels) + " pixels",
                           r.has("width") ? "width" : "height");
    if (r.has("model")) {
        request.model = r.string("model");
        request.modelGiven = true;
        if (request.model.empty() || request.model.size() > 512)
            throw RequestError("model must name a model of GET /models", "model");
    }
    if (r.has("view")) {
        readView(r.child("view"), request.view);
        request.distanceGiven = r.child("view").has("distance");
    }
    if (r.has("rotate")) readDrag(r.child("rotate"), request.change.rotateDx, request.change.rotateDy, kDragMax);
    if (r.has("pan")) readDrag(r.child("pan"), request.change.panDx, request.change.panDy, kLengthMax);
    r.number("zoom", request.change.zoom, -kLengthMax, kLengthMax);
    if (r.has("light")) readLight(r.child("light"), request.light);
    if (r.has("material")) {
        readMaterial(r.child("material"), request.material);
        request.materialGiven = true;
    }
    if (r.has("texture")) {
        request.textureGiven = true;
        if (r.string("texture") == "model")
            request.textureFromModel = true;
        else
            request.texture = readName(r, "texture", parseTextureName, "model, brick, wood, none");
    }
    if (r.has("shading")) request.shading = readName(r, "shading", parseShading, "phong, gouraud");
    if (r.has("sampling")) request.filter = readName(r, "sampling", parseSampling, "nearest, bilinear, trilinear");
    if (r.has("msaa")) {
        int samples = 0;
        r.integer("msaa", samples, 0, 64);
        if (!parseMsaa(samples)) throw RequestError("msaa must be 0, 1, 2 or 4", "msaa");
        request.antialiasing = Antialiasing::Msaa;
        request.msaa = samples;
    }
    if (r.has("aa")) {
        // `msaa` stays what it was (blit-resolved MSAA); `aa` names every method.
        // Both at once could disagree: say so rather than pick one.
        if (r.has("msaa")) throw RequestError("give aa or msaa, not both (aa \"msaa4\" is msaa 4)", "aa");
        const auto choice = parseAntialiasing(r.string("aa"));
        if (!choice) throw RequestError("aa must be one of " + std::string(kAntialiasingNames), "aa");
        request.antialiasing = choice->method;
        request.msaa = choice->msaaSamples;
    }
    r.vector<3>("background", request.background, 0.0, 1.0);
    if (r.has("lod")) readLod(r.child("lod"), request.lod);
    if (r.has("png")) readPng(r.child("png"), request.png);
    readFormat(r, request);
    return request;
}

json jsonFromQuery(const std::multimap<std::string, std::string>& params) {
    json root = json::object();
    for (const auto& [name, value] : params) {
        json* node = &root;
        std::size_t start = 0;
        while (true) {
            const auto dot = name.find('.', start);
            const std::string part = name.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
            if (part.empty()) throw RequestError("query parameter \"" + name + "\" has an empty name part", name);
            if (dot == std::string::npos) {
                if (node->contains(part)) throw RequestError("query parameter \"" + name + "\" is given twice", name);
                (*node)[part] = queryValue(value);
                break;
            }
            json& next = (*node)[part];
            if (next.is_null()) next = json::object();
            if (!next.is_object()) throw RequestError("query parameter \"" + name + "\" conflicts with another", name);
            node = &next;
            start = dot + 1;
        }
    }
    return root;
}

std::string viewToJson(const View& view) {
    const json out = {
        {"orientation", {view.orientation.w, view.orientation.x, view.orientation.y, view.orientation.z}},
        {"distance", view.distance},
        {"fov", view.fovDegrees},
        {"offset", {view.offset.x, view.offset.y}},
    };
    return jsonText(out);
}

std::string jsonText(const json& value) { return value.dump(-1, ' ', false, json::error_handler_t::replace); }

}  // namespace glserve
