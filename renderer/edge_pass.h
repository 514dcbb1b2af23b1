// The edge anti-aliasing pass (shaders/edge_aa.vert/.frag): feature edges drawn as lines over the drawn frame.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "gl_objects.h"
#include "model/camera.h"

namespace glserve {

class EdgePass {
public:
    // Compiles and links; throws GlError (with the driver's log) if it cannot,
    // or if the program lacks a uniform that draw() sets.
    EdgePass();

    // Draws `segments` (model space, as FeatureEdges::appendVisible lists
    // them: a, b, b, a per edge) into the bound framebuffer, reading the drawn
    // frame's color on unit 0 and depth on unit 1 (OffscreenTarget::bindForEdgePass()).
    // `width`, `height`: the frame's.
    void draw(const std::vector<glm::vec3>& segments, const CameraMatrices& camera, int width, int height);

private:
    gl::Program program_;
    gl::VertexArray vertexArray_;
    gl::Buffer vertices_;  // refilled every frame
    GLint frame_ = -1, depth_ = -1, size_ = -1, nearFar_ = -1, modelView_ = -1, projection_ = -1;
};

}  // namespace glserve
