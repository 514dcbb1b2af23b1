#version 300 es
// Edge anti-aliasing by analytic coverage (after Persson's "geometric
// post-process anti-aliasing"): the frame is drawn with one sample a pixel,
// so a pixel that an edge crosses took the colour of the side its center lies
// on. Each fragment of an edge's line is such a pixel: it is mixed with its
// neighbour across the line (above or below for a line flatter than 45
// degrees, else left or right) by the share of the pixel beyond the line,
// 0.5 - |offset| where the line passes `offset` pixels from the center.
// Exact for a line that crosses the pixel's far sides; where it leaves
// through a near side (steep corners) the share is an estimate.
//
// An edge that a surface hides leaves the pixel alone: the edge shows where
// it is no farther than what one of the two pixels shows, the one on its
// far side or the pixel itself. At a silhouette the side off the model shows
// what lies behind the edge; at a convex crease both faces recede from it.
// A depth test against this pixel alone would miss the silhouette's inner
// pixels, whose face, seen almost edge-on, lies nearer than the edge half a
// pixel from it.
precision highp float;

uniform sampler2D u_frame;  // the frame as drawn (read with texelFetch)
uniform highp sampler2D u_depth;  // its depth buffer, window depth in [0, 1]
uniform vec2 u_size;        // its width and height in pixels
uniform vec2 u_nearFar;     // the projection's near and far distances

// What the depths are compared in: distance along the view axis, so that the
// tolerance is a share of it wherever the edge is.
// 2fn / ((f + n) - (2 d - 1)(f - n)), written with 1 - d, which is exact
// near the far plane where the other form cancels to one float step.
float eyeDistance(float windowDepth) {
    float n = u_nearFar.x, f = u_nearFar.y;
    return f * n / (n + (1.0 - windowDepth) * (f - n));
}

// How much farther than both pixels an edge may be and still show: a
// concave crease's faces come nearer than it. And the depth compared is two
// steps of the 24-bit buffer behind the pixels', which near the far plane of
// a close near plane (the eye 1e-3 from a face) span more than this share.
const float kDepthSlack = 0.002;
const float kTwoDepthSteps = 2.0 / 16777216.0;

flat in vec3 v_line;

layout(location = 0) out vec4 o_color;

void main() {
    // From normalized device coordinates to window pixels: x_ndc = 2 x / width - 1.
    vec3 line = vec3(2.0 * v_line.x / u_size.x, 2.0 * v_line.y / u_size.y, v_line.z - v_line.x - v_line.y);
    ivec2 texel = ivec2(gl_FragCoord.xy);
    vec4 self = texelFetch(u_frame, texel, 0);
    float across = max(abs(line.x), abs(line.y));
    // A line seen end-on projects to a point: it bounds nothing in the picture.
    if (!(across > 1e-30)) {
        o_color = self;
        return;
    }
    float side = dot(line, vec3(gl_FragCoord.xy, 1.0));
    bool shallow = abs(line.y) >= abs(line.x);
    float offset = -side / (shallow ? line.y : line.x);  // from the center to the line, along y (shallow) or x
    // Past half a pixel the line misses this pixel (a line's ends); NaN where
    // the line's coordinates overflowed. Either way: nothing to mix.
    if (!(abs(offset) <= 0.5)) {
        o_color = self;
        return;
    }
    ivec2 step = shallow ? ivec2(0, offset > 0.0 ? 1 : -1) : ivec2(offset > 0.0 ? 1 : -1, 0);
    ivec2 neighbour = clamp(texel + step, ivec2(0), ivec2(u_size) - 1);
    float farther = max(texelFetch(u_depth, texel, 0).r, texelFetch(u_depth, neighbour, 0).r);
    float edge = eyeDistance(gl_FragCoord.z);
    float behind = eyeDistance(min(farther + kTwoDepthSteps, 1.0));
    if (edge > behind * (1.0 + kDepthSlack)) {
        o_color = self;
        return;
    }
    float share = 0.5 - abs(offset);
    o_color = mix(self, texelFetch(u_frame, neighbour, 0), share);
}
