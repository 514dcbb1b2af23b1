#version 300 es
// Gouraud shading: the interpolated vertex lighting times the texture color.
precision highp float;

uniform sampler2D u_texture;

in vec3 v_colorFront;
in vec3 v_colorBack;
in vec2 v_texCoord;

layout(location = 0) out vec4 o_color;

void main() {
    vec3 light = gl_FrontFacing ? v_colorFront : v_colorBack;
    vec4 texel = texture(u_texture, v_texCoord);
    vec3 lit = texel.rgb * light;
    o_color = vec4(clamp(lit, 0.0, 1.0), 1.0);
}
