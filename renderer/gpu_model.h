// A loaded Model's GL resources, uploaded once per context: a VAO and buffers per primitive, its textures.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "gl_objects.h"
#include "builtin_textures.h"
#include "model/frame_spec.h"
#include "model/bounding_sphere.h"
#include "model/lod.h"
#include "model/model.h"
#include "shading_program.h"

namespace glserve {

// What a frame's level of detail will draw, counted before drawing (GpuModel::estimate).
struct DrawEstimate {
    std::size_t triangles = 0;  // at the levels the frame selects, primitives outside the frustum left out
    std::size_t seams = 0;      // the feature edges those levels have that are not smooth (FeatureEdges::seamCount)
    double pixels = 0.0;        // the model's bounding sphere as a disc on the frame, at most the frame
};

// What one frame drew: the levels chosen, the triangles submitted, what was culled.
struct DrawStats {
    std::size_t triangles = 0;        // submitted to GL
    std::size_t fullTriangles = 0;    // level 0 of every primitive, culled ones included
    int primitivesDrawn = 0;
    int primitivesCulled = 0;         // outside the frustum
    int clustersCulled = 0;           // of the levels drawn: outside the frustum or facing away
    std::vector<int> levels;          // levels[k]: primitives drawn at level k
    int normalMapped = 0;             // of those, drawn with their level's normal map
    int untextured = 0;               // of those, drawn white without a texture sample (BaseTexture::White)
    double maxProjectedError = 0.0;   // pixels: the largest projected error among the levels drawn
    bool edgePass = false;            // gpaa's pass ran (then edgeLines is its count, 0 included)
    std::size_t edgeLines = 0;        // gpaa: the feature edges drawn as lines (0 for other methods)
    bool edgeLinesOverflowed = false;  // gpaa: more than EdgeLines::maxLines; none drawn, the frame is aliased
};

// The programs a model's primitives draw with (the renderer owns them).
struct DrawPrograms {
    const ShadingProgram& plain;             // in use for the frame when draw() is called
    const ShadingProgram* mapped = nullptr;  // Phong with a level's normal map (NormalSource::Mapped)
    const ShadingProgram* masked = nullptr;  // alpha-tested materials (AlphaTest::Mask)
    // plain's and mapped's twins for a primitive whose texture is the white
    // one (BaseTexture::White): the same bytes without the sample.
    const ShadingProgram* plainWhite = nullptr;
    const ShadingProgram* mappedWhite = nullptr;
};

class GpuModel {
public:
    // `float32Filterable`: the context has OES_texture_float_linear. Textures
    // go up as the built-in ones do: float mip chains built on the CPU.
    GpuModel(const Model& model, bool float32Filterable);

    // Draws every primitive with `programs.plain` (already in use for `frame`): each
    // with its material's coefficients, or frame.material where given; with
    // frame.texture where given, else its material's own base texture or
    // built-in one (from `builtins`, which also give the white texture where a
    // primitive has no texture coordinates, and the samplers). Per primitive: culled when its
    // bounding sphere is outside the frustum, else drawn at the level that
    // frame.lod selects (model/lod.h; a level with a normal map counts its
    // error divided by frame.lod.mappedErrorScale); back faces culled where its material
    // is single-sided or the primitive is closed and wound outward. A level with
    // clusters (Primitive::clusters, LodLevel::clusters) draws only those in the
    // frustum and, where its back faces are culled, not facing away, as few
    // draws as runs of them. Primitives go nearest first, and a small model's
    // triangles too (sortsTriangles). Leaves GL_CULL_FACE disabled.
    // `edges`, if given, gains the feature edges that can show of each level
    // drawn (FeatureEdges::appendVisible), for the edge pass.
    // A level with a normal map (LodLevel::normalMap) draws from its own
    // vertices with `programs.mapped` where given (Phong), which then stays in use
    // until a level without one; else with `programs.plain` and its vertex normals.
    // A primitive whose texture is the white one draws with the White twin of
    // its program where given.
    // A primitive whose material tests alpha (PhongMaterial::coverageCutoff)
    // draws with `programs.masked` (AlphaTest::Mask, vertex normals), never culls its
    // back faces unless its material is single-sided (its holes show them), and
    // gives the edge pass no edges (its outline is its texture's, which the
    // pass cannot see).
    DrawStats draw(const DrawPrograms& programs, const FrameSpec& frame, const BuiltinTextures& builtins,
                   EdgeLines* edges = nullptr) const;

    // The coarsest level of any primitive that has a normal map, -1 if none (the renderer's warm-up draws it).
    int coarsestMappedLevel() const;

    std::size_t primitiveCount() const { return primitives_.size(); }
    bool autoGpaa() const { return autoGpaa_; }  // Model::autoGpaa
    // The frame's triangles and covered pixels as draw() would select them
    // (`mappedProgram`: as with a normal-mapped program, Phong), for choosing
    // the anti-aliasing before the target is bound.
    DrawEstimate estimate(const FrameSpec& frame, bool mappedProgram) const;

private:
    struct Level {
        std::size_t offsetBytes = 0;  // into the primitive's one index buffer, which holds every level
        GLsizei indexCount = 0;
        // A level with its own normals (LodLevel::normals) draws through its own
        // vertex array: the primitive's positions and texture coordinates, these normals.
        std::optional<gl::VertexArray> vertexArray;
        std::optional<gl::Buffer> normals;
        // With a normal map: three vertices a triangle in index order, each
        // with its map coordinates, drawn by glDrawArrays; the map's texture.
        struct Mapped {
            gl::VertexArray vertexArray;
            gl::Buffer vertices;
            std::optional<gl::Buffer> colors;  // one a corner, where the primitive has vertex colours
            gl::Texture2D texture;
            GLsizei vertexCount = 0;
        };
        std::shared_ptr<Mapped> mapped;  // shared: Level is copied into its vector
        std::vector<Cluster> clusters;   // Primitive::clusters or LodLevel::clusters: offsets in this level's indices
    };
    struct GpuPrimitive {
        gl::VertexArray vertexArray;
        gl::Buffer vertices, indices;
        std::optional<gl::Buffer> colors;  // Primitive::colors, where it has them
        std::vector<Level> levels;    // level 0 (full) first
        std::vector<double> errors;   // model units, by level; errors[0] = 0
        BoundingSphere sphere;        // model space
        std::uint32_t material = 0;
        bool hasTexCoords = false;
        bool closedOutward = false;   // Primitive::closedOutward: back faces never show
        std::shared_ptr<const FeatureEdges> edges;  // by level
        // A small model's level 0, sorted per view (sortTriangles); empty: drawn in the file's order.
        struct TriangleOrder {
            std::vector<std::uint32_t> indices;      // level 0's, in the file's order
            std::vector<glm::dvec3> centroids;       // one per triangle
            std::vector<std::uint32_t> uploaded;     // triangle numbers in the order the index buffer holds them
            std::vector<std::uint32_t> scratch;      // the indices in a new order, before they go up
        };
        std::unique_ptr<TriangleOrder> order;  // mutable through the pointer: draw() re-sorts it
    };
    static std::shared_ptr<Level::Mapped> uploadMapped(const Primitive& p, const LodLevel& lod);
    // Uploads level 0's triangles nearest first for this view unless they
    // already are: llvmpipe tests depth before shading, so a hidden face drawn
    // after the face in front of it costs no shading. Measured on the house:
    // 1.4-1.8x its render-and-readback frames/s at 512.
    static void sortTriangles(const GpuPrimitive& p, const glm::dmat4& modelView);
    // The errors the selector compares, by level: a level drawn with its
    // normal map divided by lod.mappedErrorScale (FrameSpec), the rest as built.
    // `scratch` holds the scaled copy when one is needed; else p.errors itself.
    static std::span<const double> selectionErrors(const GpuPrimitive& p, const LodSettings& lod, bool mappedProgram,
                                                   std::vector<double>& scratch);
    // A frame's frustum planes, level-of-detail view and eye (model space).
    struct FrameGeometry {
        std::array<glm::dvec4, 6> planes;
        LodView lodView;
        glm::dvec3 eye;
    };
    static FrameGeometry geometry(const FrameSpec& frame);
    static double eyeDistance(const GpuPrimitive& p, const FrameSpec& frame);  // to its bounding sphere's centre
    // The base texture `p` draws with: frame.texture where given, else its
    // material's own or built-in one; white without texture coordinates.
    GLuint textureFor(const GpuPrimitive& p, const FrameSpec& frame, const BuiltinTextures& builtins) const;
    // Whether `p` draws with the masked program (its material tests alpha, and one is in use).
    bool alphaTested(const GpuPrimitive& p, bool maskedProgram) const;
    // The level `p` draws at in `frame` (the request's, or the coarsest within its pixel error),
    // as drawn with a normal-mapped program (`mappedProgram`) and an alpha-masked one (`maskedProgram`).
    std::size_t levelFor(const GpuPrimitive& p, const FrameSpec& frame, const FrameGeometry& g, bool mappedProgram,
                         bool maskedProgram, std::vector<double>& scratch) const;
    // By the nearest point of each bounding sphere to the eye (model space):
    // drawn in this order, nearer parts fill depth first and the rasterizer's
    // early depth test skips the shading of what they hide.
    std::vector<const GpuPrimitive*> nearestFirst(const glm::dvec3& eye) const;

    std::vector<GpuPrimitive> primitives_;
    std::vector<bool> doubleSided_;        // by material
    std::vector<double> alphaCutoffs_;     // by material: PhongMaterial::coverageCutoff, 0 where none
    std::vector<double> baseAlphas_;       // by material
    std::vector<Material> materials_;      // the model's, as the shader takes them
    std::vector<int> baseTextures_;        // by material: index into textures_, -1 none
    std::vector<TextureName> builtinTextures_;  // by material: where it has no base texture
    std::vector<gl::Texture2D> textures_;
    bool autoGpaa_ = false;
    glm::dvec3 boundsCenter_{0.0};  // Model::bounds' sphere
    double boundsRadius_ = 0.0;
};

}  // namespace glserve
