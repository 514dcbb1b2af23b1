// A CPU renderer of the same scene in double precision: the yardstick for every accuracy claim.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "model/frame_spec.h"
#include "model/image.h"
#include "model/model.h"

namespace glserve {

// Colors in [0, 1] (clamped per sample, then averaged, as an MSAA resolve does),
// rows top to bottom like Image.
struct ReferenceFrame {
    int width = 0, height = 0;
    std::vector<glm::dvec3> color;
    std::vector<double> coverage;  // share of the pixel's samples the model covers, 0..1
    // The face (set of coplanar triangles) that every sample of the pixel
    // shows; kMixedFaces where they differ or some show the background.
    std::vector<int> face;
    static constexpr int kMixedFaces = -1;

    const glm::dvec3& at(int x, int y) const { return color[static_cast<std::size_t>(y) * width + x]; }
};

// Renders `frame` of `model` (frame.model and msaaSamples are not read) with
// samplesPerAxis^2 samples per pixel: 1 is GL's single sample at the pixel
// center; 8 is the anti-aliased ground truth. Written for correctness:
// near-plane clipping, pixel centers, the top-left fill rule,
// perspective-correct interpolation, depth test, GL's texture sampling,
// two-sided lighting as the shaders do. Each primitive as GpuModel draws it:
// frame.material where given, else its material's coefficients; frame.texture
// where given, else its own base texture or built-in one; white without
// texture coordinates; textures sampled from the float mip chains GL gets;
// single-sided materials' back faces culled. A z-buffer, linear in triangles.
// `face` numbers surfaces joined through shared vertices (the house's faces;
// a model's parts between seams), and pixels at a depth discontinuity (the
// model folding over itself) count as mixed, so that an interior pixel is
// away from silhouettes, seams and depth edges.
ReferenceFrame renderReference(const Model& model, const FrameSpec& frame, int samplesPerAxis = 1);

// The reference's colors as an 8-bit RGBA frame (clamped, rounded), row 0 at
// the top, to compare with a rendered frame by diffImages.
Image quantized(const ReferenceFrame& frame);

}  // namespace glserve
