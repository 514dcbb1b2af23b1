// The server's model catalog: names from paths, refusals said and skipped, the GPU budget over all models.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "codec/image_decode.h"
#include "codec/png_codec.h"
#include "model/paper_mesh.h"
#include "server/model_catalog.h"

namespace glserve {
namespace {

namespace fs = std::filesystem;

struct Folder {
    fs::path path = fs::temp_directory_path() / ("glserve-catalog-test-" + std::to_string(std::random_device{}()));
    Folder() { fs::create_directories(path / "deep"); }
    ~Folder() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    void write(const std::string& name, const std::string& text) const {
        fs::create_directories((path / name).parent_path());
        std::ofstream(path / name, std::ios::binary) << text;
    }
};

const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";  // 108 GPU bytes

// A server's catalog: the built-in house first, then `paths`.
ModelCatalog load(const std::vector<std::string>& paths, const ModelLoadOptions& options) {
    return ModelCatalog::load(builtinHouse(), "built-in", paths, options);
}

TEST(ModelCatalog, NamesModelsByTheirPathAndSkipsWhatIsRefused) {
    Folder f;
    f.write("a.obj", kTriangle);
    f.write("deep/b.OBJ", kTriangle);
    f.write("house.obj", kTriangle);                  // the house's name is taken
    f.write("bad.obj", "v 0 0 0\nf 1 2 3\n");         // out of range
    f.write("notes.txt", "not a model");              // not looked at
    const ModelCatalog c = load({f.path.string(), (f.path / "a.obj").string()}, {});
    ASSERT_EQ(c.entries().size(), 3u);
    EXPECT_EQ(c.entries()[0]->name, "house");
    EXPECT_EQ(c.entries()[1]->name, "a");
    EXPECT_EQ(c.entries()[2]->name, "deep/b");
    EXPECT_EQ(c.find("deep/b"), 2);
    EXPECT_EQ(c.find("house"), 0);
    EXPECT_EQ(c.entries()[0]->model.contentHash, builtinHouse().contentHash);
    ASSERT_EQ(c.refused().size(), 3u);  // bad.obj, house.obj, and a.obj again by its file name
    std::string reasons;
    for (const auto& r : c.refused()) reasons += r.reason + "\n";
    EXPECT_NE(reasons.find("bad.obj: line 2: vertex index 2 is out of range"), std::string::npos) << reasons;
    EXPECT_NE(reasons.find("the name \"house\" is taken"), std::string::npos) << reasons;
    EXPECT_NE(reasons.find("the name \"a\" is taken"), std::string::npos) << reasons;
    EXPECT_EQ(c.models().size(), 3u);
}

TEST(ModelCatalog, TheGpuBudgetCoversAllModelsTogether) {
    Folder f;
    f.write("a.obj", kTriangle);
    f.write("b.obj", kTriangle);
    ModelLoadOptions options;
    // The house and one triangle model fit, a second does not: the house is uploaded to every context too.
    options.limits.maxGpuBytes = builtinHouse().gpuBytes() + 200;
    const ModelCatalog c = load({f.path.string()}, options);
    ASSERT_EQ(c.entries().size(), 2u);
    ASSERT_EQ(c.refused().size(), 1u);
    const std::string limit = "over the limit of " + std::to_string(options.limits.maxGpuBytes) + " (--max-gpu-bytes)";
    EXPECT_NE(c.refused()[0].reason.find(limit), std::string::npos) << c.refused()[0].reason;
}

TEST(ModelCatalog, AModelMayNameFilesAnywhereBelowItsModelsFolderButNotOutside) {
    // Exporters put textures in a sibling folder (../textures/x.png): inside the --models folder it loads.
    Folder f;
    Image red(1, 1, 4);
    red.pixels = {200, 10, 10, 255};
    const std::string png = encodePng(red);
    f.write("textures/t.png", png);
    f.write("materials/m.mtl", "newmtl red\nKd 1 1 1\nmap_Kd ../textures/t.png\n");
    const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl red\nf 1/1 2/2 3/3\n";
    f.write("objects/a.obj", "mtllib ../materials/m.mtl\n" + triangle);
    f.write("objects/out.obj", "mtllib ../../outside.mtl\n" + triangle);
    ModelLoadOptions options;
    options.decodeImage = textureImageDecoder();
    const ModelCatalog c = load({f.path.string()}, options);
    ASSERT_TRUE(c.find("objects/a")) << (c.refused().empty() ? "" : c.refused()[0].reason);
    const Model& a = c.entries()[std::size_t(*c.find("objects/a"))]->model;
    ASSERT_EQ(a.textures.size(), 1u);
    EXPECT_EQ(a.textures[0].image.pixels, red.pixels);
    ASSERT_EQ(c.refused().size(), 1u);
    EXPECT_NE(c.refused()[0].reason.find("resolves outside the models folder"), std::string::npos) << c.refused()[0].reason;
    // Named on its own (not found below a --models folder), the file's folder is its root.
    const ModelCatalog alone = load({(f.path / "objects/a.obj").string()}, options);
    ASSERT_EQ(alone.refused().size(), 1u);
    EXPECT_NE(alone.refused()[0].reason.find("it leaves the model's folder"), std::string::npos) << alone.refused()[0].reason;
}

TEST(ModelCatalog, AFileNameIsDataMadePrintable) {
    Folder f;
    f.write("caf\xe9.obj", kTriangle);  // Latin-1, not UTF-8
    f.write("caf\xe8.obj", kTriangle);
    f.write("tab\there.obj", kTriangle);
    f.write("gr\xc3\xbc\xc3\x9f.obj", kTriangle);  // UTF-8 stays as it is
    f.write("bad\xff.obj", "v 0 0 0\nf 1 2 3\n");
    const ModelCatalog c = load({f.path.string()}, {});
    std::set<std::string> names;
    for (const auto& e : c.entries()) names.insert(e->name);
    EXPECT_EQ(names, (std::set<std::string>{"house", "caf\\xE9", "caf\\xE8", "tab\\x09here", "gr\xc3\xbc\xc3\x9f"}));
    // The list is JSON whatever the names were, and names no folder of the server's.
    const std::string text = c.toJson();
    ASSERT_TRUE(nlohmann::json::accept(text)) << text;
    const auto body = nlohmann::json::parse(text);
    ASSERT_EQ(body.at("refused").size(), 1u);
    EXPECT_EQ(body["refused"][0].at("path"), "bad\\xFF.obj");
    EXPECT_EQ(text.find(f.path.string()), std::string::npos) << "an absolute path of the server's: " << text;
    EXPECT_EQ(c.entries()[1]->path.find('/'), std::string::npos) << c.entries()[1]->path;
}

TEST(ModelCatalog, PrintableNameEscapesWhatIsNotPrintableUtf8) {
    EXPECT_EQ(printableName("plain/name"), "plain/name");
    EXPECT_EQ(printableName("\x1b[31mred"), "\\x1B[31mred");
    EXPECT_EQ(printableName("\xed\xa0\x80"), "\\xED\\xA0\\x80");  // a UTF-16 surrogate is not UTF-8
    EXPECT_EQ(printableName("\xc0\xaf"), "\\xC0\\xAF");              // nor an overlong '/'
    EXPECT_EQ(printableName("\xe2\x82\xac"), "\xe2\x82\xac");         // the euro sign is
}

}  // namespace
}  // namespace glserve
