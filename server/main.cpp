// glserve's entry point: parse the command line, run the command, turn failures into one line.
#include <iostream>
#include <string>
#include <vector>

#include "bake_command.h"
#include "cli.h"
#include "codec/png_codec.h"
#include "renderer/heap_tuning.h"
#include "log.h"
#include "render_command.h"
#include "serve_command.h"

int main(int argc, char** argv) {
    using namespace glserve;
    // Before any thread: llvmpipe's per-draw buffers stay in the heap (renderer/heap_tuning.h).
    if (heapTuningEnabled("keep")) keepFreedHeapMemory();
    // libpng's warnings (a damaged chunk in a PNG we read) become log lines.
    setPngWarningSink([](std::string_view message) { logWarning(message); });
    try {
        const Command command = parseCommandLine(std::vector<std::string>(argv + 1, argv + argc));
        if (const auto* help = std::get_if<HelpCommand>(&command)) {
            std::cout << help->text;
            return 0;
        }
        if (const auto* render = std::get_if<RenderCommand>(&command)) return runRenderCommand(*render);
        if (const auto* texture = std::get_if<TextureCommand>(&command)) return runTextureCommand(*texture);
        if (const auto* bake = std::get_if<BakeCommand>(&command)) return runBakeCommand(*bake);
        return runServeCommand(std::get<ServeCommand>(command));
    } catch (const UsageError& e) {
        std::cerr << "glserve: " << e.what() << "\n";
        return 2;
    } catch (const RequestError& e) {
        std::cerr << "glserve: bad request" << (e.field.empty() ? "" : " (field " + e.field + ")") << ": " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "glserve: " << e.what() << "\n";
        return 1;
    }
}
