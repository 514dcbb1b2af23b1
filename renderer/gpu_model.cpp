#include "gpu_model.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <numeric>

#include "model/draw_order.h"
#include "model/mip_chain.h"

namespace glserve {
namespace {

// Sorting is per frame on the CPU: worth it for the house's 14 triangles, not
// for a model of a hundred thousand (its own order is kept).
constexpr std::size_t kMostTrianglesSorted = 4096;

struct GpuVertex {  // the interleaved layout both programs' attributes read
    float position[3];
    float normal[3];
    float texCoord[2];
};

struct MappedVertex {  // a normal-mapped level's: GpuVertex's, and where the corner lies in the map
    float position[3];
    float normal[3];
    float texCoord[2];
    float normalCoord[2];
};

void floatAttribute(GLuint location, GLint size, GLsizei stride, std::size_t offset) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offset));
}

}  // namespace

// A level's own vertices, one per corner, and its map as an RGBA8 texture
// (bilinear, no mipmaps: each triangle's cell has a gutter for one texel of
// filtering, not for a mip chain's).
std::shared_ptr<GpuModel::Level::Mapped> GpuModel::uploadMapped(const Primitive& p, const LodLevel& lod) {
    auto out = std::make_shared<Level::Mapped>();
    const NormalMap& map = *lod.normalMap;
    const std::vector<glm::vec3>& normals = lod.normals.size() == p.positions.size() ? lod.normals : p.normals;
    std::vector<MappedVertex> data(lod.indices.size());
    for (std::size_t i = 0; i < data.size(); ++i) {
        const std::uint32_t v = lod.indices[i];
        const glm::vec2 uv = p.texCoords.empty() ? glm::vec2(0.0f) : p.texCoords[v];
        data[i] = {{p.positions[v].x, p.positions[v].y, p.positions[v].z},
                   {normals[v].x, normals[v].y, normals[v].z},
                   {uv.x, uv.y},
                   {map.coords[i].x, map.coords[i].y}};
    }
    out->vertexCount = static_cast<GLsizei>(data.size());
    glBindVertexArray(out->vertexArray.id());
    glBindBuffer(GL_ARRAY_BUFFER, out->vertices.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(MappedVertex)), data.data(), GL_STATIC_DRAW);
    floatAttribute(kPositionAttribute, 3, sizeof(MappedVertex), offsetof(MappedVertex, position));
    floatAttribute(kNormalAttribute, 3, sizeof(MappedVertex), offsetof(MappedVertex, normal));
    floatAttribute(kTexCoordAttribute, 2, sizeof(MappedVertex), offsetof(MappedVertex, texCoord));
    floatAttribute(kNormalCoordAttribute, 2, sizeof(MappedVertex), offsetof(MappedVertex, normalCoord));
    if (!p.colors.empty()) {
        std::vector<glm::vec3> colors(lod.indices.size());
        for (std::size_t i = 0; i < colors.size(); ++i) colors[i] = p.colors[lod.indices[i]];
        out->colors.emplace();
        glBindBuffer(GL_ARRAY_BUFFER, out->colors->id());
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(colors.size() * sizeof(glm::vec3)), colors.data(), GL_STATIC_DRAW);
        floatAttribute(kColorAttribute, 3, sizeof(glm::vec3), 0);
    }
    glBindVertexArray(0);
    glBindTexture(GL_TEXTURE_2D, out->texture.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, map.width, map.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, map.texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
    return out;
}

GpuModel::GpuModel(const Model& model, bool float32Filterable)
    : autoGpaa_(model.autoGpaa), boundsCenter_(model.bounds.center()), boundsRadius_(model.bounds.radius()) {
    const bool small = model.triangleCount() <= kMostTrianglesSorted;
    for (const PhongMaterial& m : model.materials) {
        materials_.push_back({m.ambient, m.diffuse, m.specular, m.shininess});
        baseTextures_.push_back(m.baseTexture);
        builtinTextures_.push_back(m.builtinTexture);
        doubleSided_.push_back(m.doubleSided);
        alphaCutoffs_.push_back(m.coverageCutoff());
        baseAlphas_.push_back(m.baseAlpha);
    }
    for (const ModelTexture& t : model.textures) textures_.push_back(uploadTexture(buildMipChain(t.image), float32Filterable));
    for (const Primitive& p : model.primitives) {
        GpuPrimitive& gp = primitives_.emplace_back();
        gp.material = p.material;
        gp.sphere = boundingSphere(p.positions);
        gp.hasTexCoords = !p.texCoords.empty();
        gp.closedOutward = p.closedOutward;
        // Built at load for these levels; a primitive whose level count changed since gets its own
        // (the count is what is checked: loadModel builds both from the same lods, once).
        gp.edges = p.edges && p.edges->levelCount() == p.lods.size() + 1 ? p.edges
                                                                         : std::make_shared<const FeatureEdges>(featureEdges(p));
        std::vector<std::uint32_t> indices = p.indices;
        gp.levels.push_back({0, static_cast<GLsizei>(p.indices.size()), std::nullopt, std::nullopt, nullptr, p.clusters});
        gp.errors.push_back(0.0);
        for (const LodLevel& lod : p.lods) {
            gp.levels.push_back({indices.size() * sizeof(std::uint32_t), static_cast<GLsizei>(lod.indices.size()),
                                 std::nullopt, std::nullopt, nullptr, lod.clusters});
            gp.errors.push_back(lod.error);
            indices.insert(indices.end(), lod.indices.begin(), lod.indices.end());
        }
        std::vector<GpuVertex> data(p.positions.size());
        for (std::size_t i = 0; i < data.size(); ++i) {
            const glm::vec2 uv = gp.hasTexCoords ? p.texCoords[i] : glm::vec2(0.0f);
            data[i] = {{p.positions[i].x, p.positions[i].y, p.positions[i].z},
                       {p.normals[i].x, p.normals[i].y, p.normals[i].z},
                       {uv.x, uv.y}};
        }
        glBindBuffer(GL_ARRAY_BUFFER, gp.vertices.id());
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(GpuVertex)), data.data(), GL_STATIC_DRAW);
        glBindVertexArray(0);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gp.indices.id());
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
                     indices.data(), GL_STATIC_DRAW);
        if (!p.colors.empty()) {
            gp.colors.emplace();
            glBindBuffer(GL_ARRAY_BUFFER, gp.colors->id());
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(p.colors.size() * sizeof(glm::vec3)), p.colors.data(),
                         GL_STATIC_DRAW);
        }
        // A vertex array over the interleaved vertices; `normals`, if given, replaces their normal.
        auto describe = [&](GLuint vertexArray, const gl::Buffer* normals) {
            glBindVertexArray(vertexArray);
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gp.indices.id());
            glBindBuffer(GL_ARRAY_BUFFER, gp.vertices.id());
            const auto attribute = floatAttribute;
            attribute(kPositionAttribute, 3, sizeof(GpuVertex), offsetof(GpuVertex, position));
            attribute(kTexCoordAttribute, 2, sizeof(GpuVertex), offsetof(GpuVertex, texCoord));
            if (normals) {
                glBindBuffer(GL_ARRAY_BUFFER, normals->id());
                attribute(kNormalAttribute, 3, sizeof(glm::vec3), 0);
            } else {
                attribute(kNormalAttribute, 3, sizeof(GpuVertex), offsetof(GpuVertex, normal));
            }
            if (gp.colors) {  // else the shaders do not read it (u_vertexColors off)
                glBindBuffer(GL_ARRAY_BUFFER, gp.colors->id());
                attribute(kColorAttribute, 3, sizeof(glm::vec3), 0);
            }
            glBindVertexArray(0);
        };
        describe(gp.vertexArray.id(), nullptr);
        if (small && p.lods.empty() && p.clusters.empty()) {
            gp.order = std::make_unique<GpuPrimitive::TriangleOrder>();
            gp.order->indices = p.indices;
            gp.order->centroids = triangleCentroids(p.positions, p.indices);
            gp.order->uploaded.resize(gp.order->centroids.size());
            std::iota(gp.order->uploaded.begin(), gp.order->uploaded.end(), 0u);
        }
        for (std::size_t k = 0; k < p.lods.size(); ++k)
            if (p.lods[k].normalMap && p.lods[k].normalMap->coords.size() == p.lods[k].indices.size())
                gp.levels[k + 1].mapped = uploadMapped(p, p.lods[k]);
        for (std::size_t k = 0; k < p.lods.size(); ++k) {
            const std::vector<glm::vec3>& normals = p.lods[k].normals;
            if (normals.size() != p.positions.size()) continue;  // the primitive's own
            Level& level = gp.levels[k + 1];
            level.normals.emplace();
            glBindBuffer(GL_ARRAY_BUFFER, level.normals->id());
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(normals.size() * sizeof(glm::vec3)), normals.data(),
                         GL_STATIC_DRAW);
            level.vertexArray.emplace();
            describe(level.vertexArray->id(), &*level.normals);
        }
        gl::checkError(("GpuModel: uploading " + model.name).c_str());
    }
}

namespace {

// The frustum's six planes in model space (Gribb and Hartmann: sums and
// differences of clip = projection * modelView's rows), normalized, inside >= 0.
std::array<glm::dvec4, 6> frustumPlanes(const CameraMatrices& camera) {
    const glm::dmat4 clip = camera.projection * camera.modelView;
    auto row = [&](int i) { return glm::dvec4(clip[0][i], clip[1][i], clip[2][i], clip[3][i]); };
    std::array<glm::dvec4, 6> planes = {row(3) + row(0), row(3) - row(0), row(3) + row(1),
                                        row(3) - row(1), row(3) + row(2), row(3) - row(2)};
    for (glm::dvec4& p : planes) p /= std::max(glm::length(glm::dvec3(p)), 1e-300);
    return planes;
}

bool outside(const std::array<glm::dvec4, 6>& planes, const glm::vec3& center, float radius) {
    const glm::dvec3 c(center);
    for (const glm::dvec4& p : planes)
        if (glm::dot(glm::dvec3(p), c) + p.w < -double(radius)) return true;
    return false;
}

void drawRange(std::size_t offsetBytes, std::size_t firstIndex, std::size_t count) {
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(count), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(offsetBytes + firstIndex * sizeof(std::uint32_t)));
}

// Submits the clusters in view (and, where back faces are culled, not facing
// away) as one range for each run of them: a level's clusters are contiguous
// in its indices, in order. Returns how many were left out.
template <typename Submit>
int drawVisibleClusters(const std::vector<Cluster>& clusters, const std::array<glm::dvec4, 6>& planes, bool frustumCull,
                        bool backFaceCull, const glm::dvec3& eye, Submit&& submit) {
    int culled = 0;
    std::size_t runStart = 0, runCount = 0;
    for (const Cluster& c : clusters) {
        if ((frustumCull && outside(planes, c.center, c.radius)) || (backFaceCull && facesAway(c, eye))) {
            ++culled;
            continue;
        }
        if (runCount > 0 && runStart + runCount != c.firstIndex) {
            submit(runStart, runCount);
            runCount = 0;
        }
        if (runCount == 0) runStart = c.firstIndex;
        runCount += c.indexCount;
    }
    if (runCount > 0) submit(runStart, runCount);
    return culled;
}

}  // namespace

std::vector<const GpuModel::GpuPrimitive*> GpuModel::nearestFirst(const glm::dvec3& eye) const {
    std::vector<std::pair<double, const GpuPrimitive*>> keyed;
    keyed.reserve(primitives_.size());
    for (const GpuPrimitive& p : primitives_)
        keyed.push_back({glm::length(glm::dvec3(p.sphere.center) - eye) - double(p.sphere.radius), &p});
    // Stable: equal keys keep the file's order, so a frame's bytes never depend on the sort.
    std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<const GpuPrimitive*> order;
    order.reserve(keyed.size());
    for (const auto& [key, p] : keyed) order.push_back(p);
    return order;
}

std::span<const double> GpuModel::selectionErrors(const GpuPrimitive& p, const LodSettings& lod, bool mappedProgram,
                                                  std::vector<double>& scratch) {
    if (!mappedProgram || !lod.normalMaps || !(lod.mappedErrorScale > 0.0)) return p.errors;
    scratch.assign(p.errors.begin(), p.errors.end());
    for (std::size_t k = 0; k < scratch.size(); ++k)
        if (p.levels[k].mapped) scratch[k] /= lod.mappedErrorScale;
    return scratch;
}

void GpuModel::sortTriangles(const GpuPrimitive& p, const glm::dmat4& modelView) {
    GpuPrimitive::TriangleOrder& o = *p.order;
    std::vector<std::uint32_t> order = glserve::nearestFirst(o.centroids, modelView);
    if (order == o.uploaded) return;
    o.uploaded = std::move(order);
    o.scratch.clear();
    for (const std::uint32_t t : o.uploaded)
        for (std::size_t k = 0; k < 3; ++k) o.scratch.push_back(o.indices[3 * t + k]);
    // Level 0 is first in the index buffer; the buffer is the bound vertex array's own.
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, p.indices.id());
    glBufferSubData(GL_ELEMENT_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(o.scratch.size() * sizeof(std::uint32_t)),
                    o.scratch.data());
}

int GpuModel::coarsestMappedLevel() const {
    int coarsest = -1;
    for (const GpuPrimitive& p : primitives_)
        for (std::size_t k = 0; k < p.levels.size(); ++k)
            if (p.levels[k].mapped) coarsest = std::max(coarsest, static_cast<int>(k));
    return coarsest;
}

GpuModel::FrameGeometry GpuModel::geometry(const FrameSpec& frame) {
    return {frustumPlanes(frame.camera),
            LodView{static_cast<double>(frame.height), 1.0 / frame.camera.projection[1][1], frame.camera.nearPlane},
            glm::dvec3(glm::inverse(frame.camera.modelView) * glm::dvec4(0.0, 0.0, 0.0, 1.0))};
}

double GpuModel::eyeDistance(const GpuPrimitive& p, const FrameSpec& frame) {
    // The model-view is rigid (a rotation and a translation): radii keep their length.
    return glm::length(glm::dvec3(frame.camera.modelView * glm::dvec4(glm::dvec3(p.sphere.center), 1.0)));
}

bool GpuModel::alphaTested(const GpuPrimitive& p, bool maskedProgram) const {
    return maskedProgram && alphaCutoffs_[p.material] > 0.0;
}

std::size_t GpuModel::levelFor(const GpuPrimitive& p, const FrameSpec& frame, const FrameGeometry& g, bool mappedProgram,
                               bool maskedProgram, std::vector<double>& scratch) const {
    return frame.lod.level >= 0 ? std::min(static_cast<std::size_t>(frame.lod.level), p.levels.size() - 1)
                                : selectLevel(selectionErrors(p, frame.lod, mappedProgram && !alphaTested(p, maskedProgram), scratch),
                                              eyeDistance(p, frame), p.sphere.radius, g.lodView, frame.lod.maxPixelError);
}

DrawEstimate GpuModel::estimate(const FrameSpec& frame, bool mappedProgram) const {
    DrawEstimate out;
    const FrameGeometry g = geometry(frame);
    std::vector<double> scratch;
    for (const GpuPrimitive& p : primitives_) {
        if (frame.lod.frustumCull && outside(g.planes, p.sphere.center, p.sphere.radius)) continue;
        const std::size_t level = levelFor(p, frame, g, mappedProgram, true, scratch);
        out.triangles += p.levels[level].indexCount / 3;
        if (level < p.edges->levelCount()) out.seams += p.edges->seamCount(level);
    }
    // The bounding sphere's disc: radius r at distance d spans r / (d tan(fov / 2)) of the half-height.
    const double d = glm::length(glm::dvec3(frame.camera.modelView * glm::dvec4(boundsCenter_, 1.0)));
    const double all = double(frame.width) * frame.height;
    const double halfHeight = 0.5 * frame.height * frame.camera.projection[1][1];
    const double r = boundsRadius_ / d * halfHeight;
    out.pixels = d > boundsRadius_ ? std::min(all, 3.141592653589793 * r * r) : all;
    return out;
}

GLuint GpuModel::textureFor(const GpuPrimitive& p, const FrameSpec& frame, const BuiltinTextures& builtins) const {
    if (!p.hasTexCoords) return builtins.texture(TextureName::None);  // white: the material colours alone
    if (frame.texture) return builtins.texture(*frame.texture);
    const int own = baseTextures_[p.material];
    if (own >= 0) return textures_[static_cast<std::size_t>(own)].id();
    return builtins.texture(builtinTextures_[p.material]);
}

DrawStats GpuModel::draw(const DrawPrograms& programs, const FrameSpec& frame, const BuiltinTextures& builtins,
                         EdgeLines* edges) const {
    const ShadingProgram& program = programs.plain;
    const ShadingProgram* mapped = programs.mapped;
    const ShadingProgram* masked = programs.masked;
    DrawStats stats;
    const FrameGeometry g = geometry(frame);
    const std::array<glm::dvec4, 6>& planes = g.planes;
    const LodView& lodView = g.lodView;
    const glm::dvec3& eye = g.eye;  // model space
    glActiveTexture(GL_TEXTURE0);
    glBindSampler(0, builtins.sampler(frame.filter));
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    bool culling = false;
    const ShadingProgram* inUse = &program;
    std::vector<double> errorScratch;  // selectionErrors' when it scales, reused across primitives
    for (const GpuPrimitive* primitive : nearestFirst(eye)) {
        const GpuPrimitive& p = *primitive;
        stats.fullTriangles += static_cast<std::size_t>(p.levels[0].indexCount) / 3;
        if (frame.lod.frustumCull && outside(planes, p.sphere.center, p.sphere.radius)) {
            ++stats.primitivesCulled;
            continue;
        }
        const double distance = eyeDistance(p, frame);
        const bool masking = alphaTested(p, masked != nullptr);
        const std::size_t level = levelFor(p, frame, g, mapped != nullptr, masked != nullptr, errorScratch);
        if (stats.levels.size() <= level) stats.levels.resize(level + 1, 0);
        ++stats.levels[level];
        ++stats.primitivesDrawn;
        stats.maxProjectedError =
            std::max(stats.maxProjectedError, projectedErrorPixels(p.errors[level], distance, p.sphere.radius, lodView));

        // A single-sided material hides its back faces; a double-sided one shows
        // them (the house's inside), except on a closed surface wound outward,
        // which has none in view from outside (the eye never enters a model).
        const bool cull = frame.lod.backFaceCull && (!doubleSided_[p.material] || (p.closedOutward && !masking));
        if (edges && !masking) p.edges->appendVisible(level, eye, cull, *edges);
        if (cull != culling) {
            if (cull) glEnable(GL_CULL_FACE);
            else glDisable(GL_CULL_FACE);
            culling = cull;
        }
        const Level::Mapped* levelMap =
            mapped && frame.lod.normalMaps && !masking ? p.levels[level].mapped.get() : nullptr;
        const GLuint texture = textureFor(p, frame, builtins);
        const ShadingProgram* wanted = masking ? masked : levelMap ? mapped : &program;
        if (texture == builtins.texture(TextureName::None) && !masking) {
            const ShadingProgram* white = levelMap ? programs.mappedWhite : programs.plainWhite;
            if (white) {
                wanted = white;
                ++stats.untextured;
            }
        }
        if (wanted != inUse) {
            wanted->use(frame);
            inUse = wanted;
        }
        if (masking) inUse->setAlphaCutoff(alphaCutoffs_[p.material], baseAlphas_[p.material]);
        inUse->setMaterial(frame.material.value_or(materials_[p.material]));
        inUse->setVertexColors(p.colors.has_value());
        glBindTexture(GL_TEXTURE_2D, texture);
        const Level& drawn = p.levels[level];
        GLsizei vertices = drawn.indexCount;
        if (levelMap) {
            glActiveTexture(GL_TEXTURE0 + kNormalMapUnit);
            glBindTexture(GL_TEXTURE_2D, levelMap->texture.id());
            glActiveTexture(GL_TEXTURE0);
            glBindVertexArray(levelMap->vertexArray.id());
            vertices = levelMap->vertexCount;
            ++stats.normalMapped;
        } else {
            glBindVertexArray(drawn.vertexArray ? drawn.vertexArray->id() : p.vertexArray.id());
            if (level == 0 && p.order) sortTriangles(p, frame.camera.modelView);
        }
        // A mapped level's vertices are its indices' corners in order: the same ranges index both.
        const auto submit = [&](std::size_t first, std::size_t count) {
            if (levelMap) glDrawArrays(GL_TRIANGLES, static_cast<GLint>(first), static_cast<GLsizei>(count));
            else drawRange(drawn.offsetBytes, first, count);
            stats.triangles += count / 3;
        };
        if (drawn.clusters.empty() || (!frame.lod.frustumCull && !cull)) submit(0, static_cast<std::size_t>(vertices));
        else stats.clustersCulled += drawVisibleClusters(drawn.clusters, planes, frame.lod.frustumCull, cull, eye, submit);
    }
    glDisable(GL_CULL_FACE);
    glBindVertexArray(0);
    if (stats.normalMapped > 0) {
        glActiveTexture(GL_TEXTURE0 + kNormalMapUnit);
        glBindTexture(GL_TEXTURE_2D, 0);
        glActiveTexture(GL_TEXTURE0);
    }
    if (inUse != &program) program.use(frame);  // the caller's program in use again, as it left it
    return stats;
}

}  // namespace glserve
