// A user's scene for drawing: triangle primitives, Phong materials, decoded textures, bounds, hash.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "clusters.h"
#include "feature_edges.h"
#include "image.h"
#include "lod.h"
#include "bounds.h"
#include "frame_spec.h"  // TextureName
#include "normal_map.h"
#include "surface_bvh.h"

namespace glserve {

// A coarser index list over a primitive's own vertices (meshopt_simplify's),
// and how far its surface may stray from the full one, in model units.
struct LodLevel {
    std::vector<std::uint32_t> indices;
    double error = 0.0;
    // Empty: the primitive's normals. Else one per position: the level's own
    // vertex normals (LodOptions::prefilterNormals), for the vertices its
    // indices use; the others are the primitive's.
    std::vector<glm::vec3> normals;
    // Non-null: the full surface's normals baked for this level
    // (LodOptions::normalMaps); the renderer then draws the level from its
    // own vertices, three a triangle, with the map's coordinates.
    std::shared_ptr<const NormalMap> normalMap;
    // Runs of `indices` in cluster order (buildClusters, by buildLodChains,
    // LodOptions::levelClusters); empty: none. With a normal map the level is
    // drawn three vertices a triangle in index order, so the same runs index those.
    std::vector<Cluster> clusters;
};

// One draw: a triangle list with one material. Node transforms are already
// applied (positions in model space), so nothing above the loader walks a graph.
struct Primitive {
    std::vector<glm::vec3> positions;    // model space
    std::vector<glm::vec3> normals;      // unit length, one per position
    std::vector<glm::vec2> texCoords;    // one per position, or empty: no coordinates, drawn untextured;
                                         // GL's convention: t = 0 at the bottom of the picture
    std::vector<std::uint32_t> indices;  // triangles, three per face, each < positions.size()
    // One per position, or empty (white): a vertex colour (PLY's red, green,
    // blue) that multiplies the material's ambient and diffuse colours there.
    std::vector<glm::vec3> colors;
    std::uint32_t material = 0;          // index into Model::materials
    std::vector<LodLevel> lods;          // levels 1, 2, ... (buildLodChains), coarser each (halvings, and levels by error before them); level 0 is `indices`
    std::vector<Cluster> clusters;       // runs of `indices` (level 0) in cluster order (buildClusters, by buildLodChains); empty: none
    // Watertight, consistently wound and wound outward (isClosedOutward, set
    // by loadModel): from outside no back face can show, so culling them
    // changes no pixel. A closed surface wound inward is not: it is drawn
    // two-sided, as its material would have it.
    bool closedOutward = false;
    // Where colour can step, by level (0 = `indices`, then `lods`), for edge
    // anti-aliasing; built by loadModel once every level exists and shared by
    // every GL context's upload. Null: the upload builds its own.
    std::shared_ptr<const FeatureEdges> edges;
};

// The paper's Phong coefficients, as the loader's rule derived them from the
// file (glTF metallic-roughness or MTL; see loadModel). The texture
// multiplies all three terms, as the house's does.
struct PhongMaterial {
    std::string name;
    glm::dvec3 ambient{1.0};    // Ka
    glm::dvec3 diffuse{1.0};    // Kd
    glm::dvec3 specular{0.0};   // Ks
    double shininess = 0.0;     // n, 0..10000
    int baseTexture = -1;       // index into Model::textures, -1: none, then `builtinTexture`
    TextureName builtinTexture = TextureName::None;  // where baseTexture is -1: white, or the paper's brick (the house)
    bool doubleSided = true;    // false: back faces of this material may be culled
    // glTF's alphaMode: the coverage alpha is baseAlpha times the base texture's
    // alpha. MASK draws a fragment only where it is at least alphaCutoff;
    // BLEND is drawn as MASK at 0.5 (no sorting; the loader says so); OPAQUE
    // ignores alpha. The renderer and the reference test alike.
    enum class Alpha : std::uint8_t { Opaque, Mask, Blend };
    Alpha alpha = Alpha::Opaque;
    double alphaCutoff = 0.5;   // MASK's, in [0, 1]
    double baseAlpha = 1.0;     // baseColorFactor's alpha, in [0, 1]
    // Where a fragment's coverage alpha below this is discarded; 0: never.
    double coverageCutoff() const { return alpha == Alpha::Opaque ? 0.0 : alpha == Alpha::Blend ? 0.5 : alphaCutoff; }
};

// A decoded base color texture. RGBA8 with row 0 at t = 0 (GL's order, as
// makeTexture's), so buildMipChain(image) gives the levels GL uploads.
struct ModelTexture {
    std::string source;         // where it came from (the uri or map_Kd path, or "bufferView 3"), for messages
    Image image;
};

struct Model {
    std::string name;                     // for messages and the catalog
    std::vector<Primitive> primitives;
    std::vector<PhongMaterial> materials; // every Primitive::material indexes here
    std::vector<ModelTexture> textures;
    Bounds bounds;                        // of all positions
    std::vector<std::string> warnings;    // what was repaired or ignored, each said once, for the log
    std::vector<std::string> info;        // what the loader did (steps, counts, times), for the log
    LodBuildStats lodBuild;               // what buildLodChains did and how long it took, for the log
    struct EdgeBuildStats {
        std::size_t edges = 0;            // over every level of every primitive
        double milliseconds = 0.0;
    } edgeBuild;                          // the primitives' feature edges (Primitive::edges), for the log
    SurfaceBvh surface;                   // level 0's triangles, for the camera's collision (empty: the bounding sphere stops the eye)
    // Without a view.distance the camera frames the bounding sphere (true), or
    // stands at the paper's distance (View's default, 8: the house).
    bool framed = true;
    // What aa "auto" draws it with: gpaa (true) at every frame, where every
    // edge that can show is a crease or a boundary of large faces, as on the
    // house, where gpaa meets MSAA 4's edge error at a third of its cost; else
    // (false) chosen per frame by the renderer (kGpaaSeamsPerPixel).
    bool autoGpaa = false;
    // 64-bit FNV-1a over everything that decides the pixels (geometry,
    // materials, texture texels) in a fixed order: the ETag's model part.
    std::uint64_t contentHash = 0;

    std::size_t triangleCount() const;
    std::size_t vertexCount() const;
    // What an upload holds: 32 bytes a vertex (position, normal, texture
    // coordinate in float), 4 an index, and each texture's float mip chain
    // (16 bytes a texel, levels included) as the house's textures are uploaded.
    std::uint64_t gpuBytes() const;
};

// A file that cannot be drawn, or one that breaks a limit. The message is one
// line: the file, what is wrong, and where ("accessor 3", "line 12").
struct ModelError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Turns an image file's bytes (PNG, JPEG) into RGBA8, row 0 at the top of the
// picture, refusing from its header a size past `limits`; throws a
// std::exception with the reason. Supplied by a layer that has codecs
// (codec/image_decode.h), so that model/ depends on no image library.
using ImageDecoder = std::function<Image(std::span<const std::uint8_t> bytes, const ImageLimits& limits)>;

// The feature edges of every level of `primitive` (level 0, then its lods), for Primitive::edges.
FeatureEdges featureEdges(const Primitive& primitive);

using FileReadObserver = std::function<void(const std::string& path, const std::vector<std::uint8_t>* bytes)>;

// Sizes past which a file is refused, so that no file costs unbounded memory or time.
struct ModelLimits {
    std::uint64_t maxFileBytes = 256ull << 20;  // each file read: the model, its buffers, images, MTL
    std::uint64_t maxTriangles = 4'000'000;     // after instancing by nodes
    int maxTextureSide = 8192;                  // texels, either side
    int maxNodeDepth = 64;                      // glTF node nesting, 3DS keyframer nesting
    std::uint64_t maxGpuBytes = 1ull << 30;     // Model::gpuBytes()
    std::uint64_t maxPrimitives = 100'000;      // draw calls (glTF primitives once instanced, OBJ materials used)
};

struct ModelLoadOptions {
    ModelLimits limits;
    // The folder a model's references (buffers, images, material files) may
    // reach, above the file's own: the --models folder it was found in, so that
    // a sibling folder's textures (../textures/x.png) load. Empty: the file's folder.
    std::string root;
    ImageDecoder decodeImage;  // empty: textures are dropped (with a warning), the model draws untextured
    // Told of every file the model names as it is read (its resolved path and
    // bytes; null bytes: not there), so that a cache of the baked model knows
    // what it depends on. Empty: nobody asks.
    FileReadObserver fileRead;
    bool buildLod = true;      // loadModel builds every primitive's level-of-detail chain (model/lod.h)
    // STL, which has no normals to share: where two faces meet at more than this,
    // the edge stays sharp (each side its own normal); below it, shading is smooth.
    double creaseDegrees = 30.0;
    LodOptions lod;
};

// Loads a .gltf, .glb, .obj, .stl, .ply or .3ds file (by its extension) and every file it
// names, all confined to the file's folder, then builds its surface BVH
// (Model::surface) and its LOD chains (options.buildLod). Throws ModelError.
//
// Materials onto Phong (the one rule, for the renderer and the reference alike):
// - glTF metallic-roughness, with r = roughnessFactor and m = metallicFactor
//   clamped to [0, 1], c = baseColorFactor.rgb:
//     Ka = Kd = c (the base color texture multiplies them in the shader);
//     Ks = (1 - r) * mix(0.5, 1, m) in each channel: roughness 1 shows no highlight;
//     n  = (2 / max(r^4, 1e-4) - 2) / 4, at most 10000: Blinn-Phong's exponent for
//          GGX's alpha = r^2, over 4 for the paper's R.V (roughness 0.5: n = 7.5).
//   alphaMode MASK discards where baseColorFactor.a times the texture's alpha is
//   under alphaCutoff, BLEND as MASK at 0.5 (PhongMaterial::coverageCutoff).
//   Emission, normal, occlusion and metallic-roughness textures are ignored.
// - MTL: Ka, Kd, Ks, Ns as written (Ns clamped to 0..10000), map_Kd the texture.
// - No material: white, Ka = Kd = 1, Ks = 0 (glTF's default material).
// Colour: glTF's base color textures are sRGB-encoded. glserve lights, as the
// paper does, in that encoded space: texels are used as stored and written to
// the sRGB frame as computed, so a texture at full light shows its own colours;
// the reference renderer does the same.
Model loadModel(const std::string& path, const ModelLoadOptions& options = {});

// The parts of loadModel, for tests and fuzzing. `folder` is where the
// file's uris and mtllib/map_Kd names resolve ("" refuses every one);
// `name` is used in messages. parseGltf reads GLB or JSON by the magic bytes.
Model parseGltf(std::span<const std::uint8_t> bytes, const std::string& folder, const std::string& name,
                const ModelLoadOptions& options);
Model parseObj(std::string_view text, const std::string& folder, const std::string& name,
               const ModelLoadOptions& options);
// Binary STL (by its size: 84 + 50 bytes a triangle) or ASCII STL (several
// solids are one model). Corners are welded by exact position; normals are
// area-weighted over the faces that meet within options.creaseDegrees.
// Facet normals are only checked against the winding, which decides.
Model parseStl(std::span<const std::uint8_t> bytes, const std::string& name, const ModelLoadOptions& options);
// PLY, ASCII or binary (either byte order): the vertex element's x, y, z,
// nx, ny, nz, texture coordinates (s/t, u/v, texture_u/texture_v) and colours
// (red/green/blue, integers scaled by their type's maximum, floats as they
// are); the face element's vertex_indices (or vertex_index) lists, polygons
// as fans; every other element and property skipped by its declared type.
// Counts are checked against the file's size first. A file without faces (a
// point cloud) is refused.
Model parsePly(std::span<const std::uint8_t> bytes, const std::string& name, const ModelLoadOptions& options);
// 3D Studio: the editor's mesh objects (vertices as stored, faces, texture
// coordinates, smoothing groups onto vertex normals, faces reversed where the
// object's local matrix mirrors it) and materials (ambient, diffuse, specular
// times its strength, shininess 0..100% onto n = 0..128, the diffuse map read
// from `folder`, matched without regard to case). Cameras, lights and the
// keyframer are ignored, said once. Every chunk's length is checked against
// its parent's end, every count against its chunk.
Model parse3ds(std::span<const std::uint8_t> bytes, const std::string& folder, const std::string& name,
               const ModelLoadOptions& options);

}  // namespace glserve
