#version 300 es
// Gouraud shading: the interpolated vertex lighting times the texture color (GLSERVE_UNTEXTURED: white).
precision highp float;

#ifndef GLSERVE_UNTEXTURED
uniform sampler2D u_texture;
#endif
#ifdef GLSERVE_ALPHA_MASK
// alphaMode MASK (and BLEND, drawn as MASK): coverage under the cutoff is not drawn.
uniform float u_alphaCutoff;
uniform float u_baseAlpha;
#endif

in vec3 v_colorFront;
in vec3 v_colorBack;
#ifndef GLSERVE_UNTEXTURED
in vec2 v_texCoord;
#endif

layout(location = 0) out vec4 o_color;

void main() {
    vec3 light = gl_FrontFacing ? v_colorFront : v_colorBack;
#ifdef GLSERVE_UNTEXTURED
    vec4 texel = vec4(1.0);  // white, as phong.frag's
#else
    vec4 texel = texture(u_texture, v_texCoord);
#endif
#ifdef GLSERVE_ALPHA_MASK
    if (texel.a * u_baseAlpha < u_alphaCutoff) discard;
#endif
    vec3 lit = texel.rgb * light;
    o_color = vec4(clamp(lit, 0.0, 1.0), 1.0);
}
