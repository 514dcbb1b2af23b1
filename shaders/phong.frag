#version 300 es
// Phong shading: the normal interpolated per fragment, then the paper's
// illumination model, times the texture color (GLSERVE_UNTEXTURED: white).
precision highp float;

#pragma include "lighting.glsl"

#ifndef GLSERVE_UNTEXTURED
uniform sampler2D u_texture;
#endif
#ifdef GLSERVE_NORMAL_MAP
// A coarse level's map of the full surface's normals, model space, n * 0.5 + 0.5.
uniform sampler2D u_normalMap;
uniform mat3 u_normalMatrix;
in vec2 v_normalCoord;  // at the pixel centre (phong.vert says why)
#endif

#ifdef GLSERVE_ALPHA_MASK
// alphaMode MASK (and BLEND, drawn as MASK): coverage under the cutoff is not drawn.
uniform float u_alphaCutoff;
uniform float u_baseAlpha;
#endif

in vec3 v_position;
in vec3 v_normal;
#ifndef GLSERVE_UNTEXTURED
in vec2 v_texCoord;
#endif
in vec3 v_color;

layout(location = 0) out vec4 o_color;

void main() {
    // The face's own normal, turned towards the eye: the fallback where
    // opposite vertex normals interpolate to zero.
    vec3 face = cross(dFdx(v_position), dFdy(v_position));
    face = safeNormalize(dot(face, v_position) > 0.0 ? -face : face, vec3(0.0, 0.0, 1.0));
    // The house has no floor: seen from inside, a wall is lit from its inner
    // side. Only the interpolated normal is turned: the fallback already faces
    // the eye, and turning it again would light the fragment from behind.
#ifdef GLSERVE_NORMAL_MAP
    // The full mesh's normal where this coarse surface lies over it: the
    // level's shading follows the detail its triangles no longer have.
    vec3 normal = u_normalMatrix * (texture(u_normalMap, v_normalCoord).xyz * 2.0 - 1.0);
#else
    vec3 normal = v_normal;
#endif
    vec3 n = gl_FrontFacing ? normal : -normal;
    n = safeNormalize(n, face);
#ifdef GLSERVE_UNTEXTURED
    // White, as the texture such a primitive would sample: the same bytes, without the sample.
    vec4 texel = vec4(1.0);
#else
    vec4 texel = texture(u_texture, v_texCoord);
#endif
#ifdef GLSERVE_ALPHA_MASK
    if (texel.a * u_baseAlpha < u_alphaCutoff) discard;
#endif
    vec3 lit = texel.rgb * phongLighting(v_position, n, u_vertexColors ? v_color : vec3(1.0));
    // Ambient + diffuse + specular exceeds 1 at a highlight: clamp before 8 bits.
    o_color = vec4(clamp(lit, 0.0, 1.0), 1.0);
}
