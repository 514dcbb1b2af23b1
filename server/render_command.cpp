#include "render_command.h"

#include <fstream>
#include <iostream>
#include <sstream>

#include "api_json.h"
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

}  // namespace

int runRenderCommand(const RenderCommand& command) {
    const RenderRequest request = parseRenderRequest(readAll(command.requestPath), RequestPolicy{});
    const Mesh mesh = loadSceneMesh(command.common.meshPath);
    Renderer renderer(openDisplay(command.common.eglPlatform), mesh);
    logInfo("GL_RENDERER " + renderer.context().glRenderer() + ", GL_VERSION " + renderer.context().glVersion());

    const View view = resultingView(request, mesh.bounds);
    const RenderedFrame frame = renderer.render(frameSpecFor(request, view, mesh.bounds));
    const std::string png = encodePng(frame.image, request.png);
    writeAll(command.outPath, png);
    std::cout << "wrote " << command.outPath << " (" << request.width << "x" << request.height << ", " << png.size()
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
