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
#ifndef GLSERVE_UNTEXTURED
out vec2 v_texCoord;
#endif
out vec3 v_color;
#ifdef GLSERVE_NORMAL_MAP
// At the pixel centre, not centroid: with MSAA 4 llvmpipe's centroid (Mesa
// 22.3) drew the bunny's level 3 at 37.9 dB against full detail, the centre
// at 39.8-39.9, and the centroid result changed with the triangles' order.
// A centre outside a small triangle may read past its cell's 1.5-texel
// gutter (model/normal_map.h) into a neighbour's: measured the lesser harm.
out vec2 v_normalCoord;
#endif

void main() {
    vec4 eye = u_modelView * vec4(a_position, 1.0);
    v_position = eye.xyz;
    v_normal = u_normalMatrix * a_normal;
#ifndef GLSERVE_UNTEXTURED
    v_texCoord = a_texCoord;
#endif
    v_color = a_color;
#ifdef GLSERVE_NORMAL_MAP
    v_normalCoord = a_normalCoord;
#endif
    gl_Position = u_projection * eye;
}
