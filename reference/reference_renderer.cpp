#include "reference_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>

#include "phong_model.h"
#include "model/mip_chain.h"
#include "model/texture_gen.h"
#include "texture_sampler.h"

namespace glserve {
namespace {

// A vertex after the vertex stage: clip position and every varying.
struct ClipVertex {
    glm::dvec4 clip;
    glm::dvec3 eye;     // v_position
    glm::dvec3 normal;  // v_normal (not normalized)
    glm::dvec2 uv;      // v_texCoord
    glm::dvec3 front;   // Gouraud: v_colorFront
    glm::dvec3 back;    // Gouraud: v_colorBack
    glm::dvec3 tint;    // Phong: v_color, the vertex colour
};

ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, double t) {
    return {a.clip + (b.clip - a.clip) * t, a.eye + (b.eye - a.eye) * t, a.normal + (b.normal - a.normal) * t,
            a.uv + (b.uv - a.uv) * t, a.front + (b.front - a.front) * t, a.back + (b.back - a.back) * t,
            a.tint + (b.tint - a.tint) * t};
}

// Sutherland-Hodgman against one clip-space plane, `distance` >= 0 inside.
template <typename Distance>
std::vector<ClipVertex> clipAgainst(const std::vector<ClipVertex>& polygon, Distance distance) {
    std::vector<ClipVertex> out;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const ClipVertex& a = polygon[i];
        const ClipVertex& b = polygon[(i + 1) % polygon.size()];
        const double da = distance(a.clip), db = distance(b.clip);
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(lerp(a, b, da / (da - db)));
    }
    return out;
}

const TextureSampler* samplerFor(TextureName name) {
    static const TextureSampler brick(builtinTextureLevels(TextureName::Brick));
    static const TextureSampler wood(builtinTextureLevels(TextureName::Wood));
    switch (name) {
        case TextureName::Brick: return &brick;
        case TextureName::Wood: return &wood;
        case TextureName::None: return nullptr;  // white
    }
    return nullptr;
}

struct ScreenVertex {
    glm::dvec2 xy;  // window coordinates, y up, pixel centers at .5
    double z;       // window depth, 0..1
    double invW;
    const ClipVertex* v;
};

double cross2(glm::dvec2 a, glm::dvec2 b) { return a.x * b.y - a.y * b.x; }

// Samples exactly on an edge belong to the triangle only on its top or left
// edges, so that two triangles sharing an edge never both cover a sample.
bool ownsEdge(glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 d = b - a;  // counter-clockwise, y up
    return d.y < 0.0 || (d.y == 0.0 && d.x < 0.0);
}

// The material with its ambient and diffuse colours multiplied by a vertex colour, as lighting.glsl's tint.
Material tinted(Material m, const glm::dvec3& color) {
    m.ambient *= color;
    m.diffuse *= color;
    return m;
}

class Rasterizer {
public:
    Rasterizer(const FrameSpec& frame, int samplesPerAxis)
        : frame_(frame),
          n_(samplesPerAxis),
          sampler_(nullptr),
          material_(frame.material.value_or(Material{})),
          depth_(static_cast<std::size_t>(frame.width) * frame.height * n_ * n_, std::numeric_limits<double>::infinity()),
          color_(depth_.size(), frame.background),
          face_(depth_.size(), ReferenceFrame::kMixedFaces) {}

    // What the triangles that follow are drawn with (a primitive's material
    // and texture). `sampler` null: white. `cullBackFaces`: a
    // single-sided material's, whose triangles seen clockwise are not drawn, as GL culls them.
    // `alphaCutoff` > 0: a sample whose coverage alpha (`baseAlpha` times the
    // texture's) is under it is not drawn, as the masked shaders discard it.
    void use(const Material& material, const TextureSampler* sampler, bool cullBackFaces, double alphaCutoff = 0.0,
             double baseAlpha = 1.0) {
        material_ = material;
        sampler_ = sampler;
        cullBackFaces_ = cullBackFaces;
        alphaCutoff_ = alphaCutoff;
        baseAlpha_ = baseAlpha;
    }
    // Also treat depth discontinuities inside one surface as edges (a model
    // folding over itself): see resolve().
    void markDepthEdges() { markDepthEdges_ = true; }

    void triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, int face) {
        currentFace_ = face;
        std::vector<ClipVertex> polygon = {a, b, c};
        polygon = clipAgainst(polygon, [](const glm::dvec4& p) { return p.z + p.w; });  // near
        polygon = clipAgainst(polygon, [](const glm::dvec4& p) { return p.w - p.z; });  // far
        if (polygon.size() < 3) return;
        std::vector<ScreenVertex> screen;
        for (const auto& v : polygon) {
            const double invW = 1.0 / v.clip.w;
            const glm::dvec3 ndc = glm::dvec3(v.clip) * invW;
            const glm::dvec2 xy((ndc.x + 1.0) * 0.5 * frame_.width, (ndc.y + 1.0) * 0.5 * frame_.height);
            screen.push_back({xy, (ndc.z + 1.0) * 0.5, invW, &v});
        }
        if (cullBackFaces_) {
            double twiceArea = 0.0;  // counter-clockwise in window coordinates (y up) is positive: a front face
            for (std::size_t i = 0; i < screen.size(); ++i) {
                const glm::dvec2 &p = screen[i].xy, &q = screen[(i + 1) % screen.size()].xy;
                twiceArea += p.x * q.y - q.x * p.y;
            }
            if (twiceArea <= 0.0) return;
        }
        for (std::size_t i = 1; i + 1 < screen.size(); ++i) rasterize(screen[0], screen[i], screen[i + 1]);
    }

    ReferenceFrame resolve() const {
        ReferenceFrame out;
        out.width = frame_.width;
        out.height = frame_.height;
        out.color.assign(static_cast<std::size_t>(out.width) * out.height, glm::dvec3(0.0));
        out.coverage.assign(out.color.size(), 0.0);
        out.face.assign(out.color.size(), ReferenceFrame::kMixedFaces);
        const double perSample = 1.0 / (n_ * n_);
        for (int py = 0; py < frame_.height; ++py)
            for (int px = 0; px < frame_.width; ++px) {
                const std::size_t dst = static_cast<std::size_t>(frame_.height - 1 - py) * out.width + px;
                const int first = face_[sampleIndex(px, py, 0)];
                bool oneFace = true;
                for (int s = 0; s < n_ * n_; ++s) {
                    const std::size_t i = sampleIndex(px, py, s);
                    out.color[dst] += color_[i] * perSample;
                    if (std::isfinite(depth_[i])) out.coverage[dst] += perSample;
                    oneFace = oneFace && face_[i] == first;
                }
                if (oneFace) out.face[dst] = first;
            }
        if (markDepthEdges_) markDepthDiscontinuities(out);
        return out;
    }

private:
    // Eye-space distance along -Z of a window depth (0..1), by the frame's projection.
    double eyeDepth(double windowZ) const {
        const double n = frame_.camera.nearPlane, f = frame_.camera.farPlane;
        return 2.0 * f * n / ((f + n) - (2.0 * windowZ - 1.0) * (f - n));
    }

    // Where a surface folds over itself (the bunny's ear before its head) the
    // pixel's neighbours show another part of the same surface: which part a
    // pixel near that line shows depends on the rasterizer's snapping, so it is
    // an edge, not interior. Found by the eye depth's second difference across
    // the pixel, along x or y, exceeding 4 pixel footprints (a plane or a smooth
    // surface stays far below; a depth step of a few footprints does not).
    void markDepthDiscontinuities(ReferenceFrame& out) const {
        const int w = frame_.width, h = frame_.height;
        std::vector<double> depth(static_cast<std::size_t>(w) * h, std::numeric_limits<double>::infinity());
        for (int py = 0; py < h; ++py)
            for (int px = 0; px < w; ++px) {
                double sum = 0.0;
                int count = 0;
                for (int s = 0; s < n_ * n_; ++s) {
                    const double z = depth_[sampleIndex(px, py, s)];
                    if (std::isfinite(z)) sum += eyeDepth(z), ++count;
                }
                if (count == n_ * n_) depth[static_cast<std::size_t>(h - 1 - py) * w + px] = sum / count;
            }
        const double footprint = 2.0 / (frame_.camera.projection[1][1] * h);  // eye units a pixel, per unit of depth
        auto at = [&](int x, int y) { return depth[static_cast<std::size_t>(y) * w + x]; };
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const double z = at(x, y);
                if (!std::isfinite(z)) continue;
                const double limit = 4.0 * footprint * z;
                auto step = [&](int dx, int dy) {
                    const int x0 = x - dx, y0 = y - dy, x1 = x + dx, y1 = y + dy;
                    if (x0 < 0 || y0 < 0 || x1 >= w || y1 >= h) return false;
                    return !(std::abs(at(x0, y0) + at(x1, y1) - 2.0 * z) <= limit);  // an infinite neighbour: a step
                };
                if (step(1, 0) || step(0, 1)) out.face[static_cast<std::size_t>(y) * w + x] = ReferenceFrame::kMixedFaces;
            }
    }

    std::size_t sampleIndex(int px, int py, int s) const {
        return (static_cast<std::size_t>(py) * frame_.width + px) * n_ * n_ + s;
    }

    void rasterize(ScreenVertex s0, ScreenVertex s1, ScreenVertex s2) {
        double area = cross2(s1.xy - s0.xy, s2.xy - s0.xy);
        if (area == 0.0 || !std::isfinite(area)) return;
        const bool frontFacing = area > 0.0;  // counter-clockwise in window space: GL's default front face
        if (!frontFacing) {
            std::swap(s1, s2);
            area = -area;
        }
        const glm::dvec2 lo = glm::min(s0.xy, glm::min(s1.xy, s2.xy)), hi = glm::max(s0.xy, glm::max(s1.xy, s2.xy));
        const int x0 = std::max(0, static_cast<int>(std::floor(lo.x))), x1 = std::min(frame_.width - 1, static_cast<int>(std::ceil(hi.x)));
        const int y0 = std::max(0, static_cast<int>(std::floor(lo.y))), y1 = std::min(frame_.height - 1, static_cast<int>(std::ceil(hi.y)));
        const bool own0 = ownsEdge(s1.xy, s2.xy), own1 = ownsEdge(s2.xy, s0.xy), own2 = ownsEdge(s0.xy, s1.xy);

        // Barycentrics of any point, inside or not (for the derivatives).
        auto weights = [&](glm::dvec2 p) {
            return glm::dvec3(cross2(s2.xy - s1.xy, p - s1.xy), cross2(s0.xy - s2.xy, p - s2.xy),
                              cross2(s1.xy - s0.xy, p - s0.xy)) / area;
        };
        auto inside = [](double w, bool owns) { return w > 0.0 || (w == 0.0 && owns); };
        // The triangle's plane normal in eye space, for the fragment shader's fallback.
        const glm::dvec3 faceNormal = glm::cross(s1.v->eye - s0.v->eye, s2.v->eye - s0.v->eye);

        for (int py = y0; py <= y1; ++py)
            for (int px = x0; px <= x1; ++px)
                for (int sy = 0; sy < n_; ++sy)
                    for (int sx = 0; sx < n_; ++sx) {
                        const glm::dvec2 p(px + (sx + 0.5) / n_, py + (sy + 0.5) / n_);
                        const glm::dvec3 l = weights(p);
                        if (!inside(l.x * area, own0) || !inside(l.y * area, own1) || !inside(l.z * area, own2)) continue;
                        const double z = l.x * s0.z + l.y * s1.z + l.z * s2.z;
                        const std::size_t i = sampleIndex(px, py, sy * n_ + sx);
                        if (!(z < depth_[i])) continue;  // GL_LESS
                        if (alphaCutoff_ > 0.0 &&
                            coverageAlpha(s0, s1, s2, l, weights(p + glm::dvec2(1, 0)), weights(p + glm::dvec2(0, 1))) <
                                alphaCutoff_)
                            continue;  // discarded: neither colour nor depth
                        depth_[i] = z;
                        face_[i] = currentFace_;
                        color_[i] = shade(s0, s1, s2, l, weights(p + glm::dvec2(1, 0)), weights(p + glm::dvec2(0, 1)),
                                          frontFacing, faceNormal);
                    }
    }

    // Perspective-correct interpolation of a varying with screen barycentrics `l`.
    template <typename Member>
    static auto interpolate(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, glm::dvec3 l,
                            Member member) {
        const glm::dvec3 q(l.x * a.invW, l.y * b.invW, l.z * c.invW);
        return (q.x * (a.v->*member) + q.y * (b.v->*member) + q.z * (c.v->*member)) / (q.x + q.y + q.z);
    }

    double lodAt(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, glm::dvec3 l, glm::dvec3 lx,
                 glm::dvec3 ly) const {
        if (!sampler_) return 0.0;
        const glm::dvec2 uv = interpolate(a, b, c, l, &ClipVertex::uv);
        const glm::dvec2 size(sampler_->width(), sampler_->height());
        const glm::dvec2 dx = (interpolate(a, b, c, lx, &ClipVertex::uv) - uv) * size;
        const glm::dvec2 dy = (interpolate(a, b, c, ly, &ClipVertex::uv) - uv) * size;
        const double rho = std::max(glm::length(dx), glm::length(dy));
        return rho > 0.0 ? std::log2(rho) : -std::numeric_limits<double>::infinity();
    }

    double coverageAlpha(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, glm::dvec3 l, glm::dvec3 lx,
                         glm::dvec3 ly) const {
        if (!sampler_) return baseAlpha_;
        const glm::dvec2 uv = interpolate(a, b, c, l, &ClipVertex::uv);
        return baseAlpha_ * sampler_->sampleRgba(uv, lodAt(a, b, c, l, lx, ly), frame_.filter).a;
    }

    glm::dvec3 shade(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, glm::dvec3 l, glm::dvec3 lx,
                     glm::dvec3 ly, bool frontFacing, const glm::dvec3& faceNormal) const {
        const glm::dvec2 uv = interpolate(a, b, c, l, &ClipVertex::uv);
        const glm::dvec3 texel =
            sampler_ ? sampler_->sample(uv, lodAt(a, b, c, l, lx, ly), frame_.filter) : glm::dvec3(1.0);
        glm::dvec3 light;
        if (frame_.shading == Shading::Gouraud) {
            light = frontFacing ? interpolate(a, b, c, l, &ClipVertex::front) : interpolate(a, b, c, l, &ClipVertex::back);
        } else {
            const glm::dvec3 position = interpolate(a, b, c, l, &ClipVertex::eye);
            const glm::dvec3 face = safeNormalize(glm::dot(faceNormal, position) > 0.0 ? -faceNormal : faceNormal,
                                                  glm::dvec3(0, 0, 1));
            // As phong.frag: only the interpolated normal is turned for a back
            // face; the fallback already faces the eye.
            const glm::dvec3 normal = interpolate(a, b, c, l, &ClipVertex::normal);
            const glm::dvec3 n = safeNormalize(frontFacing ? normal : -normal, face);
            light = phongLighting(frame_.light, tinted(material_, interpolate(a, b, c, l, &ClipVertex::tint)), position, n);
        }
        return glm::clamp(texel * light, 0.0, 1.0);
    }

    const FrameSpec& frame_;
    const int n_;
    const TextureSampler* sampler_;
    Material material_;
    bool markDepthEdges_ = false;
    bool cullBackFaces_ = false;
    double alphaCutoff_ = 0.0;
    double baseAlpha_ = 1.0;
    std::vector<double> depth_;
    std::vector<glm::dvec3> color_;
    std::vector<int> face_;
    int currentFace_ = 0;
};

// A vertex as the vertex shader takes it, in double.
struct Vertex {
    glm::dvec3 position;
    glm::dvec3 normal;
    glm::dvec2 texCoord;
    glm::dvec3 color{1.0};  // white: no tint
};

ClipVertex vertexStage(const Vertex& v, const FrameSpec& frame, const Material& material) {
    const CameraMatrices& m = frame.camera;
    ClipVertex out;
    const glm::dvec4 eye = m.modelView * glm::dvec4(v.position, 1.0);
    out.eye = glm::dvec3(eye);
    out.clip = m.projection * eye;
    out.normal = m.normalMatrix * v.normal;
    out.uv = v.texCoord;
    out.tint = v.color;
    if (frame.shading == Shading::Gouraud) {
        const glm::dvec3 n = safeNormalize(out.normal, glm::dvec3(0, 0, 1));
        out.front = phongLighting(frame.light, tinted(material, v.color), out.eye, n);
        out.back = phongLighting(frame.light, tinted(material, v.color), out.eye, -n);
    }
    return out;
}

// Numbers a primitive's surfaces: triangles joined through shared vertices
// (union-find, near-linear) interpolate the same values across their common
// edges, so a pixel on such an edge looks the same whichever triangle it
// falls to; a seam (vertices duplicated to split a normal or a texture
// coordinate, the cube's edges) separates two surfaces, as a crease does the
// house's faces. Numbers start at `first`.
std::vector<int> surfaceIds(const Primitive& p, int first) {
    std::vector<std::uint32_t> parent(p.positions.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    };
    for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        const std::uint32_t a = find(p.indices[t]);
        parent[find(p.indices[t + 1])] = a;
        parent[find(p.indices[t + 2])] = a;
    }
    std::vector<int> ids(p.indices.size() / 3);
    for (std::size_t t = 0; t < ids.size(); ++t) ids[t] = first + static_cast<int>(find(p.indices[3 * t]));
    return ids;
}

}  // namespace

ReferenceFrame renderReference(const Model& model, const FrameSpec& frame, int samplesPerAxis) {
    // The model's textures as GpuModel uploads them: the same float mip chains.
    std::vector<std::vector<TextureLevel>> chains;
    chains.reserve(model.textures.size());
    for (const ModelTexture& t : model.textures) chains.push_back(buildMipChain(t.image));
    std::vector<std::unique_ptr<TextureSampler>> own;
    for (const auto& chain : chains) own.push_back(std::make_unique<TextureSampler>(chain));

    Rasterizer rasterizer(frame, std::max(samplesPerAxis, 1));
    rasterizer.markDepthEdges();
    int firstSurface = 0;
    std::vector<ClipVertex> vertices;
    for (const Primitive& p : model.primitives) {
        // GpuModel::draw's choices, one by one.
        const PhongMaterial& pm = model.materials.at(p.material);
        const Material material = frame.material.value_or(Material{pm.ambient, pm.diffuse, pm.specular, pm.shininess});
        const TextureSampler* sampler = nullptr;  // white: the material colours alone
        if (!p.texCoords.empty()) {
            if (frame.texture) sampler = samplerFor(*frame.texture);
            else if (pm.baseTexture >= 0) sampler = own.at(static_cast<std::size_t>(pm.baseTexture)).get();
            else sampler = samplerFor(pm.builtinTexture);
        }
        rasterizer.use(material, sampler, frame.lod.backFaceCull && !pm.doubleSided, pm.coverageCutoff(), pm.baseAlpha);
        vertices.clear();
        vertices.reserve(p.positions.size());
        for (std::size_t i = 0; i < p.positions.size(); ++i) {
            const Vertex v{glm::dvec3(p.positions[i]), glm::dvec3(p.normals[i]),
                           p.texCoords.empty() ? glm::dvec2(0.0) : glm::dvec2(p.texCoords[i]),
                           p.colors.empty() ? glm::dvec3(1.0) : glm::dvec3(p.colors[i])};
            vertices.push_back(vertexStage(v, frame, material));
        }
        const std::vector<int> surfaces = surfaceIds(p, firstSurface);
        for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3)
            rasterizer.triangle(vertices[p.indices[t]], vertices[p.indices[t + 1]], vertices[p.indices[t + 2]],
                                surfaces[t / 3]);
        firstSurface += static_cast<int>(p.positions.size());
    }
    return rasterizer.resolve();
}

Image quantized(const ReferenceFrame& frame) {
    Image image(frame.width, frame.height, 4);
    for (int y = 0; y < frame.height; ++y)
        for (int x = 0; x < frame.width; ++x) {
            const glm::dvec3 c = glm::clamp(frame.at(x, y), 0.0, 1.0);
            std::uint8_t* p = image.at(x, y);
            for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(c[k] * 255.0));
            p[3] = 255;
        }
    return image;
}

}  // namespace glserve
