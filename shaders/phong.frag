#version 300 es
// Phong shading: the normal interpolated per fragment, then the paper's
// illumination model, times the texture color.
precision highp float;

#pragma include "lighting.glsl"

uniform sampler2D u_texture;

in vec3 v_position;
in vec3 v_normal;
in vec2 v_texCoord;

out vec4 o_color;

void main() {
    // Where opposite vertex normals interpolate to zero, fall back to the
    // face's own normal, turned towards the eye.
    vec3 face = cross(dFdx(v_position), dFdy(v_position));
    face = safeNormalize(dot(face, v_position) > 0.0 ? -face : face, vec3(0.0, 0.0, 1.0));
    vec3 n = safeNormalize(v_normal, face);
    // The house has no floor: seen from inside, a wall is lit from its inner side.
    if (!gl_FrontFacing) n = -n;
    vec4 texel = texture(u_texture, v_texCoord);
    o_color = vec4(clamp(texel.rgb * phongLighting(v_position, n), 0.0, 1.0), 1.0);
}
