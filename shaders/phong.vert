#version 300 es
// Phong shading: transform only; the lighting is per fragment (phong.frag).

in vec3 a_position;   // model space
in vec3 a_normal;     // model space, any non-zero length
in vec2 a_texCoord;

uniform mat4 u_modelView;
uniform mat4 u_projection;
uniform mat3 u_normalMatrix;  // inverse-transpose of the model-view's 3x3: a direction takes no translation

out vec3 v_position;  // eye space
out vec3 v_normal;    // eye space, not normalized: interpolation then normalize per fragment
out vec2 v_texCoord;

void main() {
    vec4 eye = u_modelView * vec4(a_position, 1.0);
    v_position = eye.xyz;
    v_normal = u_normalMatrix * a_normal;
    v_texCoord = a_texCoord;
    gl_Position = u_projection * eye;
}
