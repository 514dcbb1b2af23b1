#include "render_command.h"

#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "api_json.h"
#include "codec/image_decode.h"
#include "frame_encoding.h"
#include "log.h"
#include "renderer/renderer.h"
#include "scene_setup.h"
#include "model/texture_gen.h"

namespace glserve {
namespace {

std::string readAll(const std::string& path) {
    std::ostringstream text;
    if (path == "-") {
        text << std::cin.rdbuf();
        return text.str();
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read the request file " + path);
    text << in.rdbuf();
    return text.str();
}

void writeAll(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + path);
}

bool endsWith(const std::string& text, std::string_view suffix) {
    return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A frame.png that holds a JPEG confuses every viewer; say so before rendering.
void requireMatchingExtension(const std::string& path, FrameFormat format) {
    const bool jpegName = endsWith(path, ".jpg") || endsWith(path, ".jpeg");
    const bool pngName = endsWith(path, ".png");
    if (format == FrameFormat::Jpeg && pngName)
        throw std::runtime_error("--out " + path + " ends in .png but the request asks for \"format\": \"jpeg\"; name it .jpg");
    if (format == FrameFormat::Png && jpegName)
        throw std::runtime_error("--out " + path + " ends in .jpg but the request's format is png; add \"format\": \"jpeg\" to the request");
}

}  // namespace

int runRenderCommand(const RenderCommand& command) {
    const RenderRequest request = parseRenderRequest(readAll(command.requestPath), RequestPolicy{});
    requireMatchingExtension(command.outPath, request.format);
    if (request.model != "house")
        throw std::runtime_error("the request names model \"" + request.model +
                                 "\"; glserve render draws a file: pass --model FILE (and no \"model\" in the request)");
    std::optional<Model> model;
    if (command.modelPath.empty()) {
        model = loadHouse(command.common.meshPath, command.common.modelLimits);
    } else {
        // The same loader, limits and messages as serve's catalog; a refusal is this command's error.
        ModelLoadOptions options;
        options.limits = command.common.modelLimits;
        options.decodeImage = textureImageDecoder();
        model = loadModel(command.modelPath, options);
        for (const auto& w : model->warnings) logWarning(w);
        logInfo("model " + command.modelPath + ": " + std::to_string(model->triangleCount()) + " triangles, " +
                std::to_string(model->primitives.size()) + " primitives");
    }
    Renderer renderer(openDisplay(command.common.eglPlatform), {&*model});
    logInfo("GL_RENDERER " + renderer.context().glRenderer() + ", GL_VERSION " + renderer.context().glVersion());

    const View view = resultingView(request, *model);
    const RenderedFrame frame = renderer.render(frameSpecFor(request, view, *model, 0));
    const EncodedFrame encoded = encodeFrame(frame.image, request);
    writeAll(command.outPath, encoded.bytes);
    std::cout << "wrote " << command.outPath << " (" << request.width << "x" << request.height << ", " << encoded.contentType
              << ", " << encoded.bytes.size()
              << " bytes)\nview: " << viewToJson(view) << "\n";
    return 0;
}

int runTextureCommand(const TextureCommand& command) {
    Image texture = makeTexture(command.name);
    texture.bottomUp = true;  // its row 0 is t = 0, the bottom of the picture
    const std::string png = encodePng(texture);
    writeAll(command.outPath, png);
    std::cout << "wrote " << command.outPath << " (" << texture.width << "x" << texture.height << ")\n";
    return 0;
}

}  // namespace glserve
