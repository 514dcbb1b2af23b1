#version 300 es
// Phong shading: transform only; the lighting is per fragment (phong.frag).

in vec3 a_position;   // model space
in vec3 a_normal;     // model space, any non-zero length
in vec2 a_texCoord;
in vec3 a_color;      // the vertex colour, where the primitive has them (u_vertexColors)
#ifdef GLSERVE_NORMAL_MAP
in vec2 a_normalCoord;  // where the vertex lies in its level's normal map (model/normal_map.h)
#endif

uniform mat4 u_modelView;
uniform mat4 u_projection;
uniform mat3 u_normalMatrix;  // inverse-transpose of the model-view's 3x3: a direction takes no translation

out vec3 v_position;  // eye space
out vec3 v_normal;    // eye space, not normalized: interpolation then normalize per fragment
out vec2 v_texCoord;
out vec3 v_color;
#ifdef GLSERVE_NORMAL_MAP
// Centroid: with MSAA a pixel centre outside the triangle would extrapolate
// past the cell's gutter into another triangle's cell.
centroid out vec2 v_normalCoord;
#endif

void main() {
    vec4 eye = u_modelView * vec4(a_position, 1.0);
    v_position = eye.xyz;
    v_normal = u_normalMatrix * a_normal;
    v_texCoord = a_texCoord;
    v_color = a_color;
#ifdef GLSERVE_NORMAL_MAP
    v_normalCoord = a_normalCoord;
#endif
    gl_Position = u_projection * eye;
}
