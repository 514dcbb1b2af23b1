#version 300 es
// Supersampling's second half: the frame was drawn at u_factor times the
// width and height; each output pixel is the mean of its u_factor^2 texels
// (a box filter, texelFetch: no filtering, no rounding between texels).
precision highp float;
precision highp int;

uniform sampler2D u_frame;  // drawn at u_factor x the output size
uniform int u_factor;       // 2 for ssaa2

layout(location = 0) out vec4 o_color;

void main() {
    ivec2 base = ivec2(gl_FragCoord.xy) * u_factor;
    vec4 sum = vec4(0.0);
    for (int y = 0; y < u_factor; ++y)
        for (int x = 0; x < u_factor; ++x) sum += texelFetch(u_frame, base + ivec2(x, y), 0);
    o_color = sum / float(u_factor * u_factor);
}
