#include "edge_pass.h"

#include <string>

#include <glm/gtc/type_ptr.hpp>

#include "embedded_shaders.h"

namespace glserve {
namespace {

constexpr GLuint kEndAttribute = 0, kOtherEndAttribute = 1;

gl::Program build() {
    const auto vertex = gl::compileShader(GL_VERTEX_SHADER, std::string(shaders::edge_aa_vert), "edge_aa.vert");
    const auto fragment = gl::compileShader(GL_FRAGMENT_SHADER, std::string(shaders::edge_aa_frag), "edge_aa.frag");
    return gl::linkProgram(vertex, fragment, "edge_aa program",
                           {{kEndAttribute, "a_position"}, {kOtherEndAttribute, "a_other"}});
}

}  // namespace

EdgePass::EdgePass() : program_(build()) {
    gl::UniformLookup location(program_);
    frame_ = location("u_frame");
    depth_ = location("u_depth");
    size_ = location("u_size");
    nearFar_ = location("u_nearFar");
    modelView_ = location("u_modelView");
    projection_ = location("u_projection");
    location.requireAll("EdgePass: the edge_aa program", "which the renderer sets");
    glBindVertexArray(vertexArray_.id());
    glBindBuffer(GL_ARRAY_BUFFER, vertices_.id());
    // Each vertex: its end, then the other end (the next vec3 in the list).
    const GLsizei stride = 2 * sizeof(glm::vec3);
    glEnableVertexAttribArray(kEndAttribute);
    glVertexAttribPointer(kEndAttribute, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    glEnableVertexAttribArray(kOtherEndAttribute);
    glVertexAttribPointer(kOtherEndAttribute, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(sizeof(glm::vec3)));
    glBindVertexArray(0);
    gl::checkError("EdgePass: setting up");
}

void EdgePass::draw(const std::vector<glm::vec3>& segments, const CameraMatrices& camera, int width, int height) {
    if (!segments.empty()) {
        glUseProgram(program_.id());
        glUniform1i(frame_, 0);
        glUniform1i(depth_, 1);
        glUniform2f(size_, static_cast<float>(width), static_cast<float>(height));
        glUniform2f(nearFar_, static_cast<float>(camera.nearPlane), static_cast<float>(camera.farPlane));
        const glm::mat4 modelView(camera.modelView), projection(camera.projection);
        glUniformMatrix4fv(modelView_, 1, GL_FALSE, glm::value_ptr(modelView));
        glUniformMatrix4fv(projection_, 1, GL_FALSE, glm::value_ptr(projection));
        glBindVertexArray(vertexArray_.id());
        glBindBuffer(GL_ARRAY_BUFFER, vertices_.id());
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(segments.size() * sizeof(glm::vec3)), segments.data(),
                     GL_STREAM_DRAW);
        glDisable(GL_DEPTH_TEST);  // the target has none: the shader compares depths itself
        glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(segments.size() / 2));
        glBindVertexArray(0);
    }
    // The next frame draws into the depth texture that bindForEdgePass() left on unit 1.
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, 0);
    glActiveTexture(GL_TEXTURE0);
}

}  // namespace glserve
