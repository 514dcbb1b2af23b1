#version 310 es
// MSAA resolved in a shader: the mean of a pixel's samples, read with
// texelFetch from the multisampled color texture (GLES 3.1). The same box
// filter as glBlitFramebuffer's resolve, as a draw instead of a blit.
precision highp float;
precision highp int;

uniform highp sampler2DMS u_samples;  // the frame as drawn, u_sampleCount samples a pixel
uniform int u_sampleCount;            // as GL allocated them (may exceed those asked for)

layout(location = 0) out vec4 o_color;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec4 sum = vec4(0.0);
    for (int i = 0; i < u_sampleCount; ++i) sum += texelFetch(u_samples, pixel, i);
    // u_sampleCount >= 2 always (OffscreenTarget refuses fewer): no division by 0.
    o_color = sum / float(u_sampleCount);
}
