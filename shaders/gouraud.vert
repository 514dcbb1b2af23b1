#version 300 es
// Gouraud shading, the paper's point of comparison: the illumination model
// per vertex, colors interpolated across the face.

#pragma include "lighting.glsl"

in vec3 a_position;
in vec3 a_normal;
in vec2 a_texCoord;
in vec3 a_color;  // the vertex colour, where the primitive has them (u_vertexColors)

uniform mat4 u_modelView;
uniform mat4 u_projection;
uniform mat3 u_normalMatrix;

out vec3 v_colorFront;  // lighting of the outer side of the face
out vec3 v_colorBack;   // of the inner side, seen where the house is open
#ifndef GLSERVE_UNTEXTURED
out vec2 v_texCoord;
#endif

void main() {
    vec4 eye = u_modelView * vec4(a_position, 1.0);
    vec3 n = safeNormalize(u_normalMatrix * a_normal, vec3(0.0, 0.0, 1.0));
    vec3 tint = u_vertexColors ? a_color : vec3(1.0);
    v_colorFront = phongLighting(eye.xyz, n, tint);
    v_colorBack = phongLighting(eye.xyz, -n, tint);
#ifndef GLSERVE_UNTEXTURED
    v_texCoord = a_texCoord;
#endif
    gl_Position = u_projection * eye;
}
