#include "model_codec.h"

#include <sys/mman.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <type_traits>

namespace glserve {

// Raw little-endian copies of these are the format: no padding may hide in them.
static_assert(std::endian::native == std::endian::little, "the baked format is written as little-endian memory");
static_assert(sizeof(glm::vec2) == 8 && sizeof(glm::vec3) == 12 && sizeof(glm::dvec3) == 24);
static_assert(sizeof(Cluster) == 52, "Cluster gained a field or padding: extend ModelCodec and bump the format");
static_assert(sizeof(SurfaceBvh::Triangle) == 36);

// A large array's fresh pages, faulted in by one call rather than one fault
// at a time as they are first written: on a virtual machine a fault can
// cost 9 us (a 4 KiB page), a batched one under 1, which is most of reading
// a model of tens of MB (bench/results/upload.md). Where the kernel cannot, the copy faults them as before.
void prefault(void* data, std::size_t bytes) {
#if defined(MADV_POPULATE_WRITE)
    constexpr std::size_t kPage = 4096, kWorthIt = 256 * 1024;
    if (bytes < kWorthIt) return;
    const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kPage - 1) & ~(kPage - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kPage - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
    (void)data;
    (void)bytes;
#endif
}

// Friend of FeatureEdges and SurfaceBvh: their parts are written as they are.
struct ModelCodec {
    static_assert(sizeof(SurfaceBvh::Node) == 32, "SurfaceBvh::Node gained a field or padding: extend ModelCodec and bump the format");
    static_assert(sizeof(FeatureEdges::Edge) == 16, "FeatureEdges::Edge gained a field or padding: extend ModelCodec and bump the format");

    class Writer {
    public:
        template <class T>
        void put(const T& value) {
            static_assert(std::is_trivially_copyable_v<T>);
            const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
            bytes.insert(bytes.end(), p, p + sizeof(T));
        }
        template <class T>
        void putVector(const std::vector<T>& values) {
            static_assert(std::is_trivially_copyable_v<T>);
            put<std::uint64_t>(values.size());
            const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
            bytes.insert(bytes.end(), p, p + values.size() * sizeof(T));
        }
        void putString(const std::string& s) {
            put<std::uint64_t>(s.size());
            bytes.insert(bytes.end(), s.begin(), s.end());
        }
        std::vector<std::uint8_t> bytes;
    };

    class Reader {
    public:
        Reader(std::span<const std::uint8_t> bytes, const std::string& name) : bytes_(bytes), name_(name) {}

        [[noreturn]] void fail(const std::string& what) const {
            throw ModelError(name_ + ": baked model is damaged: " + what);
        }
        template <class T>
        T get(const char* what) {
            static_assert(std::is_trivially_copyable_v<T>);
            need(sizeof(T), what);
            T value;
            std::memcpy(&value, bytes_.data() + at_, sizeof(T));
            at_ += sizeof(T);
            return value;
        }
        std::uint64_t count(std::size_t elementBytes, const char* what) {
            const auto n = get<std::uint64_t>(what);
            if (elementBytes != 0 && n > (bytes_.size() - at_) / elementBytes)
                fail(std::string(what) + " claims " + std::to_string(n) + " entries, more than the file holds");
            return n;
        }
        template <class T>
        std::vector<T> getVector(const char* what) {
            const std::size_t n = static_cast<std::size_t>(count(sizeof(T), what));
            std::vector<T> values;
            values.reserve(n);
            prefault(values.data(), n * sizeof(T));
            values.resize(n);
            // Copied as bytes: in the file an array need not be aligned for T.
            if (n != 0) std::memcpy(values.data(), bytes_.data() + at_, n * sizeof(T));
            at_ += n * sizeof(T);
            return values;
        }
        std::string getString(const char* what) {
            const std::size_t n = static_cast<std::size_t>(count(1, what));
            std::string s(reinterpret_cast<const char*>(bytes_.data() + at_), n);
            at_ += n;
            return s;
        }
        bool done() const { return at_ == bytes_.size(); }

    private:
        void need(std::size_t n, const char* what) const {
            if (n > bytes_.size() - at_) fail(std::string("it ends inside ") + what);
        }
        std::span<const std::uint8_t> bytes_;
        std::size_t at_ = 0;
        const std::string& name_;
    };

    // --- writing -----------------------------------------------------------

    static void putImage(Writer& w, const Image& image) {
        w.put<std::int32_t>(image.width);
        w.put<std::int32_t>(image.height);
        w.put<std::int32_t>(image.channels);
        w.put<std::uint8_t>(image.bottomUp ? 1 : 0);
        w.putVector(image.pixels);
    }

    static void putNormalMap(Writer& w, const NormalMap& map) {
        w.put<std::int32_t>(map.width);
        w.put<std::int32_t>(map.height);
        w.put<std::int32_t>(map.cellTexels);
        w.putVector(map.texels);
        w.putVector(map.coords);
        w.put(map.rmsDeviationDegrees);
    }

    static void putEdges(Writer& w, const FeatureEdges& edges) {
        w.putVector(edges.points_);
        w.put<std::uint64_t>(edges.levels_.size());
        for (const auto& level : edges.levels_) {
            w.putVector(level.faceNormals);
            w.putVector(level.seams);
            w.putVector(level.smooth);
        }
    }

    static void putPrimitive(Writer& w, const Primitive& p) {
        w.putVector(p.positions);
        w.putVector(p.normals);
        w.putVector(p.texCoords);
        w.putVector(p.indices);
        w.putVector(p.colors);
        w.put<std::uint32_t>(p.material);
        w.put<std::uint8_t>(p.closedOutward ? 1 : 0);
        w.put<std::uint64_t>(p.lods.size());
        for (const LodLevel& level : p.lods) {
            w.putVector(level.indices);
            w.put(level.error);
            w.putVector(level.normals);
            w.put<std::uint8_t>(level.normalMap ? 1 : 0);
            if (level.normalMap) putNormalMap(w, *level.normalMap);
            w.putVector(level.clusters);
        }
        w.putVector(p.clusters);
        w.put<std::uint8_t>(p.edges ? 1 : 0);
        if (p.edges) putEdges(w, *p.edges);
    }

    static void putMaterial(Writer& w, const PhongMaterial& m) {
        w.putString(m.name);
        w.put(m.ambient);
        w.put(m.diffuse);
        w.put(m.specular);
        w.put(m.shininess);
        w.put<std::int32_t>(m.baseTexture);
        w.put<std::int32_t>(static_cast<std::int32_t>(m.builtinTexture));
        w.put<std::uint8_t>(m.doubleSided ? 1 : 0);
        w.put<std::uint8_t>(static_cast<std::uint8_t>(m.alpha));
        w.put(m.alphaCutoff);
        w.put(m.baseAlpha);
    }

    static void putStrings(Writer& w, const std::vector<std::string>& strings) {
        w.put<std::uint64_t>(strings.size());
        for (const auto& s : strings) w.putString(s);
    }

    static void putLodStats(Writer& w, const LodBuildStats& s) {  // counts only: times differ run to run
        w.put<std::uint64_t>(s.levels);
        w.put<std::uint64_t>(s.primitivesWithLevels);
        w.put<std::uint64_t>(s.clusters);
        w.put<std::uint8_t>(s.budgetExhausted ? 1 : 0);
        w.put<std::uint8_t>(s.normalMapsSkipped ? 1 : 0);
        w.put<std::uint64_t>(s.normalMaps);
        w.put<std::uint64_t>(s.normalMapTexels);
    }

    static std::vector<std::uint8_t> encode(const Model& model) {
        Writer w;
        w.putString(model.name);
        w.put<std::uint64_t>(model.primitives.size());
        for (const Primitive& p : model.primitives) putPrimitive(w, p);
        w.put<std::uint64_t>(model.materials.size());
        for (const PhongMaterial& m : model.materials) putMaterial(w, m);
        w.put<std::uint64_t>(model.textures.size());
        for (const ModelTexture& t : model.textures) {
            w.putString(t.source);
            putImage(w, t.image);
        }
        w.put(model.bounds.min);
        w.put(model.bounds.max);
        putStrings(w, model.warnings);
        putLodStats(w, model.lodBuild);
        w.put<std::uint64_t>(model.edgeBuild.edges);
        w.putVector(model.surface.triangles_);
        w.putVector(model.surface.ids_);
        w.putVector(model.surface.nodes_);
        w.put<std::uint8_t>(model.framed ? 1 : 0);
        w.put<std::uint8_t>(model.autoGpaa ? 1 : 0);
        w.put(model.contentHash);
        return std::move(w.bytes);
    }

    // --- reading -----------------------------------------------------------

    static bool flag(Reader& r, const char* what) {
        const auto v = r.get<std::uint8_t>(what);
        if (v > 1) r.fail(std::string(what) + " is neither 0 nor 1");
        return v == 1;
    }

    static Image getImage(Reader& r) {
        Image image;
        image.width = r.get<std::int32_t>("a texture's width");
        image.height = r.get<std::int32_t>("a texture's height");
        image.channels = r.get<std::int32_t>("a texture's channels");
        image.bottomUp = flag(r, "a texture's row order");
        image.pixels = r.getVector<std::uint8_t>("a texture's texels");
        if (image.width < 1 || image.height < 1 || (image.channels != 3 && image.channels != 4) ||
            image.pixels.size() != static_cast<std::uint64_t>(image.width) * static_cast<std::uint64_t>(image.height) *
                                       static_cast<std::uint64_t>(image.channels))
            r.fail("a texture's size does not match its texels");
        return image;
    }

    static std::shared_ptr<const NormalMap> getNormalMap(Reader& r, std::size_t corners) {
        auto map = std::make_shared<NormalMap>();
        map->width = r.get<std::int32_t>("a normal map's width");
        map->height = r.get<std::int32_t>("a normal map's height");
        map->cellTexels = r.get<std::int32_t>("a normal map's cell size");
        map->texels = r.getVector<std::uint32_t>("a normal map's texels");
        map->coords = r.getVector<glm::vec2>("a normal map's coordinates");
        map->rmsDeviationDegrees = r.get<double>("a normal map's deviation");
        if (map->width < 1 || map->height < 1 || map->cellTexels < 1 ||
            map->texels.size() != static_cast<std::uint64_t>(map->width) * static_cast<std::uint64_t>(map->height))
            r.fail("a normal map's size does not match its texels");
        if (map->coords.size() != corners) r.fail("a normal map has coordinates for another level");
        for (const glm::vec2& c : map->coords)
            if (!(c.x >= 0.0f && c.x <= 1.0f && c.y >= 0.0f && c.y <= 1.0f)) r.fail("a normal map coordinate is outside [0, 1]");
        return map;
    }

    static void checkIndices(Reader& r, const std::vector<std::uint32_t>& indices, std::size_t vertices, const char* what) {
        if (indices.size() % 3 != 0) r.fail(std::string(what) + " is not whole triangles");
        for (std::uint32_t i : indices)
            if (i >= vertices) r.fail(std::string(what) + " names a vertex that does not exist");
    }

    template <class V>
    static void checkFinite(Reader& r, const std::vector<V>& values, const char* what) {
        for (const V& v : values)
            for (int k = 0; k < V::length(); ++k)
                if (!std::isfinite(v[k])) r.fail(std::string(what) + " holds a number that is not finite");
    }

    static std::shared_ptr<const FeatureEdges> getEdges(Reader& r, std::size_t levels) {
        auto edges = std::make_shared<FeatureEdges>();
        edges->points_ = r.getVector<glm::vec3>("feature edge points");
        const auto n = r.count(24, "feature edge levels");
        if (n != levels) r.fail("feature edges for another number of levels");
        edges->levels_.resize(static_cast<std::size_t>(n));
        for (auto& level : edges->levels_) {
            level.faceNormals = r.getVector<glm::vec3>("feature edge faces");
            level.seams = r.getVector<FeatureEdges::Edge>("seams");
            level.smooth = r.getVector<FeatureEdges::Edge>("smooth edges");
            for (const auto* list : {&level.seams, &level.smooth})
                for (const auto& e : *list) {
                    const auto face = [&](std::uint32_t f) { return f == FeatureEdges::kAnyFace || f < level.faceNormals.size(); };
                    if (e.a >= edges->points_.size() || e.b >= edges->points_.size() || !face(e.face0) || !face(e.face1))
                        r.fail("a feature edge names a point or face that does not exist");
                }
        }
        return edges;
    }

    // Runs of whole triangles inside a list of `indexCount` indices.
    static std::vector<Cluster> getClusters(Reader& r, std::size_t indexCount, const char* what) {
        std::vector<Cluster> clusters = r.getVector<Cluster>(what);
        for (const Cluster& c : clusters) {
            if (c.firstIndex % 3 != 0 || c.indexCount % 3 != 0 || c.firstIndex > indexCount ||
                c.indexCount > indexCount - c.firstIndex)
                r.fail(std::string(what) + ": a cluster lies outside the indices it runs over");
            const auto finite3 = [](const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
            const bool finite = finite3(c.center) && finite3(c.coneApex) && finite3(c.coneAxis) && std::isfinite(c.coneCutoff);
            if (!finite || !(c.radius >= 0.0f) || !std::isfinite(c.radius))
                r.fail(std::string(what) + ": a cluster's bounds are not finite");
        }
        return clusters;
    }

    // Its material index is checked once the materials are read (they follow).
    static Primitive getPrimitive(Reader& r) {
        Primitive p;
        p.positions = r.getVector<glm::vec3>("positions");
        p.normals = r.getVector<glm::vec3>("normals");
        p.texCoords = r.getVector<glm::vec2>("texture coordinates");
        p.indices = r.getVector<std::uint32_t>("indices");
        p.colors = r.getVector<glm::vec3>("colours");
        p.material = r.get<std::uint32_t>("a material index");
        p.closedOutward = flag(r, "closedOutward");
        const std::size_t vertices = p.positions.size();
        if (p.normals.size() != vertices || (!p.texCoords.empty() && p.texCoords.size() != vertices) ||
            (!p.colors.empty() && p.colors.size() != vertices))
            r.fail("a primitive's attributes differ in count");
        checkFinite(r, p.positions, "positions");
        checkFinite(r, p.normals, "normals");
        checkFinite(r, p.texCoords, "texture coordinates");
        checkFinite(r, p.colors, "colours");
        checkIndices(r, p.indices, vertices, "a primitive's indices");
        p.lods.resize(static_cast<std::size_t>(r.count(8 + 8 + 8 + 1 + 8, "levels of detail")));
        for (LodLevel& level : p.lods) {
            level.indices = r.getVector<std::uint32_t>("a level's indices");
            checkIndices(r, level.indices, vertices, "a level's indices");
            level.error = r.get<double>("a level's error");
            if (!(level.error >= 0.0) || !std::isfinite(level.error)) r.fail("a level's error is not a finite number >= 0");
            level.normals = r.getVector<glm::vec3>("a level's normals");
            if (!level.normals.empty() && level.normals.size() != vertices) r.fail("a level's normals differ in count");
            checkFinite(r, level.normals, "a level's normals");
            if (flag(r, "a level's normal map")) level.normalMap = getNormalMap(r, level.indices.size());
            level.clusters = getClusters(r, level.indices.size(), "a level's clusters");
        }
        p.clusters = getClusters(r, p.indices.size(), "clusters");
        if (flag(r, "feature edges")) p.edges = getEdges(r, 1 + p.lods.size());
        return p;
    }

    // Its texture index is checked once the textures are read (they follow).
    static PhongMaterial getMaterial(Reader& r) {
        PhongMaterial m;
        m.name = r.getString("a material's name");
        m.ambient = r.get<glm::dvec3>("a material's ambient colour");
        m.diffuse = r.get<glm::dvec3>("a material's diffuse colour");
        m.specular = r.get<glm::dvec3>("a material's specular colour");
        m.shininess = r.get<double>("a material's shininess");
        m.baseTexture = r.get<std::int32_t>("a material's texture");
        const auto builtin = r.get<std::int32_t>("a material's built-in texture");
        m.doubleSided = flag(r, "a material's sidedness");
        const auto alpha = r.get<std::uint8_t>("a material's alpha mode");
        if (alpha > static_cast<std::uint8_t>(PhongMaterial::Alpha::Blend)) r.fail("a material's alpha mode is unknown");
        m.alpha = static_cast<PhongMaterial::Alpha>(alpha);
        m.alphaCutoff = r.get<double>("a material's alpha cutoff");
        m.baseAlpha = r.get<double>("a material's base alpha");
        if (!(m.alphaCutoff >= 0.0 && m.alphaCutoff <= 1.0) || !(m.baseAlpha >= 0.0 && m.baseAlpha <= 1.0))
            r.fail("a material's alpha or alpha cutoff is outside 0..1");
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(m.ambient[k]) || !std::isfinite(m.diffuse[k]) || !std::isfinite(m.specular[k]))
                r.fail("a material colour is not finite");
        if (!(m.shininess >= 0.0 && m.shininess <= 10000.0)) r.fail("a material's shininess is outside 0..10000");
        if (m.baseTexture < -1) r.fail("a material names a texture that does not exist");
        if (builtin < static_cast<int>(TextureName::Brick) || builtin > static_cast<int>(TextureName::None))
            r.fail("a material names an unknown built-in texture");
        m.builtinTexture = static_cast<TextureName>(builtin);
        return m;
    }

    // Every inner node's children lie after it and the tree is no deeper than
    // SurfaceBvh's search stack: a damaged tree would loop or overflow it.
    static void checkBvh(Reader& r, const SurfaceBvh& bvh) {
        if (bvh.ids_.size() != bvh.triangles_.size()) r.fail("the surface BVH's ids differ in count from its triangles");
        if (bvh.nodes_.empty() != bvh.triangles_.empty()) r.fail("the surface BVH has triangles without nodes, or nodes without triangles");
        constexpr std::size_t kMaxDepth = 100;
        std::vector<std::pair<std::uint32_t, std::size_t>> stack;
        if (!bvh.nodes_.empty()) stack.push_back({0, 1});
        std::size_t visited = 0;
        while (!stack.empty()) {
            const auto [index, depth] = stack.back();
            stack.pop_back();
            if (++visited > bvh.nodes_.size() || depth > kMaxDepth) r.fail("the surface BVH is not a tree of bounded depth");
            const auto& node = bvh.nodes_[index];
            if (node.count != 0) {
                if (node.first > bvh.triangles_.size() || node.count > bvh.triangles_.size() - node.first)
                    r.fail("a surface BVH leaf lies outside its triangles");
                continue;
            }
            if (index + 1u >= bvh.nodes_.size() || node.first <= index + 1u || node.first >= bvh.nodes_.size())
                r.fail("a surface BVH node names a child that does not follow it");
            stack.push_back({index + 1u, depth + 1});
            stack.push_back({node.first, depth + 1});
        }
    }

    static Model decode(std::span<const std::uint8_t> bytes, const std::string& name) {
        Reader r(bytes, name);
        Model model;
        model.name = r.getString("the model's name");
        // Each count's minimum bytes an entry bounds what it may claim.
        model.primitives.resize(static_cast<std::size_t>(r.count(8 * 5 + 4 + 1 + 8 + 8 + 1, "primitives")));
        for (Primitive& p : model.primitives) p = getPrimitive(r);
        model.materials.resize(static_cast<std::size_t>(r.count(8 + 24 * 3 + 8 + 4 + 4 + 1, "materials")));
        for (PhongMaterial& m : model.materials) m = getMaterial(r);
        model.textures.resize(static_cast<std::size_t>(r.count(8 + 13 + 8, "textures")));
        for (ModelTexture& t : model.textures) {
            t.source = r.getString("a texture's source");
            t.image = getImage(r);
        }
        for (const Primitive& p : model.primitives)
            if (p.material >= model.materials.size()) r.fail("a primitive names a material that does not exist");
        for (const PhongMaterial& m : model.materials)
            if (m.baseTexture >= static_cast<std::int64_t>(model.textures.size()))
                r.fail("a material names a texture that does not exist");
        model.bounds.min = r.get<glm::dvec3>("the bounds");
        model.bounds.max = r.get<glm::dvec3>("the bounds");
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(model.bounds.min[k]) || !std::isfinite(model.bounds.max[k]) || model.bounds.min[k] > model.bounds.max[k])
                r.fail("the bounds are not finite and ordered");
        model.warnings.resize(static_cast<std::size_t>(r.count(8, "warnings")));
        for (std::string& w : model.warnings) w = r.getString("a warning");
        model.lodBuild.levels = r.get<std::uint64_t>("the LOD counts");
        model.lodBuild.primitivesWithLevels = r.get<std::uint64_t>("the LOD counts");
        model.lodBuild.clusters = r.get<std::uint64_t>("the LOD counts");
        model.lodBuild.budgetExhausted = flag(r, "the LOD counts");
        model.lodBuild.normalMapsSkipped = flag(r, "the LOD counts");
        model.lodBuild.normalMaps = r.get<std::uint64_t>("the LOD counts");
        model.lodBuild.normalMapTexels = r.get<std::uint64_t>("the LOD counts");
        model.edgeBuild.edges = r.get<std::uint64_t>("the edge count");
        model.surface.triangles_ = r.getVector<SurfaceBvh::Triangle>("the surface BVH's triangles");
        model.surface.ids_ = r.getVector<std::uint32_t>("the surface BVH's ids");
        model.surface.nodes_ = r.getVector<SurfaceBvh::Node>("the surface BVH's nodes");
        checkBvh(r, model.surface);
        model.framed = flag(r, "framed");
        model.autoGpaa = flag(r, "autoGpaa");
        model.contentHash = r.get<std::uint64_t>("the content hash");
        if (!r.done()) r.fail("bytes follow the model's end");
        return model;
    }
};

std::vector<std::uint8_t> encodeModel(const Model& model) { return ModelCodec::encode(model); }

Model decodeModel(std::span<const std::uint8_t> bytes, const std::string& name) { return ModelCodec::decode(bytes, name); }

}  // namespace glserve
