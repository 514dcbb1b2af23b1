#version 300 es
// FXAA: a post-process edge filter over the frame drawn with one sample a
// pixel (after T. Lottes' FXAA 3.11, its "quality" form). Where the luma of a
// pixel and its four neighbours spans enough contrast, it finds the edge's
// orientation, walks along the edge both ways to its ends, and reads the frame
// once more, moved across the edge by as much as the pixel's place along the
// edge says the edge covers it (plus a sub-pixel blend for lone pixels).
// Elsewhere the pixel passes unchanged, so flat and textured interiors keep
// their exact colors unless their texture itself has such contrast.
precision highp float;

uniform sampler2D u_frame;  // the frame, bilinear, clamped at the border
uniform vec2 u_texelSize;   // 1 / the frame's size in pixels

layout(location = 0) out vec4 o_color;

// Contrast below max(kEdgeMin, kEdgeShare * the brightest luma) is no edge.
const float kEdgeMin = 0.0312;
const float kEdgeShare = 0.125;
// How much of the sub-pixel blend to apply (0: none, 1: softest).
const float kSubpixel = 0.75;
// Search steps each way along the edge: FXAA 3.11's quality preset 12 (5
// steps, strides 1, 1.5, 2, 4, 12 pixels). Its 12-step presets cost twice as
// much on llvmpipe, which runs every step for every pixel of a SIMD block,
// for a larger edge error here (bench/results/antialiasing.md).
const int kSteps = 5;

float luma(vec3 color) { return dot(color, vec3(0.299, 0.587, 0.114)); }
vec3 frameAt(vec2 uv) { return textureLod(u_frame, uv, 0.0).rgb; }
float lumaAt(vec2 uv) { return luma(frameAt(uv)); }
// A neighbour's luma: textureLodOffset's offset must be a constant expression, so a macro.
#define LUMA_OFFSET(uv, offset) luma(textureLodOffset(u_frame, uv, 0.0, offset).rgb)

// The search's stride at step i (1..kSteps-1; step 0 is one pixel), in pixels: fine near the pixel, coarse far.
float stepScale(int i) {
    if (i == 1) return 1.5;
    if (i == 2) return 2.0;
    if (i == 3) return 4.0;
    return 12.0;
}

void main() {
    vec2 uv = gl_FragCoord.xy * u_texelSize;  // the pixel's center
    vec3 center = frameAt(uv);
    float lumaC = luma(center);
    float lumaS = LUMA_OFFSET(uv, ivec2(0, -1));
    float lumaN = LUMA_OFFSET(uv, ivec2(0, 1));
    float lumaW = LUMA_OFFSET(uv, ivec2(-1, 0));
    float lumaE = LUMA_OFFSET(uv, ivec2(1, 0));
    float lumaMax = max(lumaC, max(max(lumaS, lumaN), max(lumaW, lumaE)));
    float lumaMin = min(lumaC, min(min(lumaS, lumaN), min(lumaW, lumaE)));
    float range = lumaMax - lumaMin;
    if (range < max(kEdgeMin, lumaMax * kEdgeShare)) {
        o_color = vec4(center, 1.0);
        return;
    }
    float lumaSW = LUMA_OFFSET(uv, ivec2(-1, -1));
    float lumaNE = LUMA_OFFSET(uv, ivec2(1, 1));
    float lumaNW = LUMA_OFFSET(uv, ivec2(-1, 1));
    float lumaSE = LUMA_OFFSET(uv, ivec2(1, -1));
    float lumaSN = lumaS + lumaN;
    float lumaWE = lumaW + lumaE;

    // A horizontal edge changes luma from south to north (second differences).
    float horizontal = abs(lumaSW + lumaNW - 2.0 * lumaW) + 2.0 * abs(lumaSN - 2.0 * lumaC) + abs(lumaSE + lumaNE - 2.0 * lumaE);
    float vertical = abs(lumaSW + lumaSE - 2.0 * lumaS) + 2.0 * abs(lumaWE - 2.0 * lumaC) + abs(lumaNW + lumaNE - 2.0 * lumaN);
    bool isHorizontal = horizontal >= vertical;

    // The side of the pixel the edge lies on: the neighbour across it with the steeper change.
    float luma1 = isHorizontal ? lumaS : lumaW;
    float luma2 = isHorizontal ? lumaN : lumaE;
    float gradient1 = luma1 - lumaC;
    float gradient2 = luma2 - lumaC;
    bool side1 = abs(gradient1) >= abs(gradient2);
    float gradientScaled = 0.25 * max(abs(gradient1), abs(gradient2));
    float across = isHorizontal ? u_texelSize.y : u_texelSize.x;  // one pixel across the edge
    float lumaEdge;  // the luma halfway across the edge
    if (side1) {
        across = -across;
        lumaEdge = 0.5 * (luma1 + lumaC);
    } else {
        lumaEdge = 0.5 * (luma2 + lumaC);
    }

    // Walk along the edge, on it (half a pixel across), both ways, until the
    // luma there leaves the edge's (its end), or the steps run out.
    vec2 onEdge = uv;
    if (isHorizontal) onEdge.y += 0.5 * across;
    else onEdge.x += 0.5 * across;
    vec2 along = isHorizontal ? vec2(u_texelSize.x, 0.0) : vec2(0.0, u_texelSize.y);
    vec2 uv1 = onEdge - along;
    vec2 uv2 = onEdge + along;
    float end1 = lumaAt(uv1) - lumaEdge;
    float end2 = lumaAt(uv2) - lumaEdge;
    bool done1 = abs(end1) >= gradientScaled;
    bool done2 = abs(end2) >= gradientScaled;
    for (int i = 1; i < kSteps && !(done1 && done2); ++i) {
        if (!done1) {
            uv1 -= along * stepScale(i);
            end1 = lumaAt(uv1) - lumaEdge;
            done1 = abs(end1) >= gradientScaled;
        }
        if (!done2) {
            uv2 += along * stepScale(i);
            end2 = lumaAt(uv2) - lumaEdge;
            done2 = abs(end2) >= gradientScaled;
        }
    }

    // The nearer end decides: a pixel near the end of an edge segment is
    // covered least, one in its middle about half (the staircase's step).
    float distance1 = isHorizontal ? uv.x - uv1.x : uv.y - uv1.y;
    float distance2 = isHorizontal ? uv2.x - uv.x : uv2.y - uv.y;
    bool nearer1 = distance1 < distance2;
    float nearest = min(distance1, distance2);
    float edgeLength = distance1 + distance2;  // > 0: each end is at least a pixel away
    float offset = 0.5 - nearest / edgeLength;
    // Only if the luma at that end moves away from the edge as the center does
    // (else the pixel is the step's far side and stays).
    bool centerDarker = lumaC < lumaEdge;
    bool sameWay = ((nearer1 ? end1 : end2) < 0.0) != centerDarker;
    float edgeOffset = sameWay ? offset : 0.0;

    // A lone pixel (a thin line, a dot) has no edge to walk: blend it with
    // its neighbourhood by how much it stands out.
    float lumaAverage = (2.0 * (lumaSN + lumaWE) + lumaSW + lumaSE + lumaNW + lumaNE) / 12.0;
    float standOut = clamp(abs(lumaAverage - lumaC) / range, 0.0, 1.0);  // range > 0 here
    float subpixel = smoothstep(0.0, 1.0, standOut);
    subpixel = subpixel * subpixel * kSubpixel;

    float shift = max(edgeOffset, subpixel);
    vec2 moved = uv;
    if (isHorizontal) moved.y += shift * across;
    else moved.x += shift * across;
    o_color = vec4(frameAt(moved), 1.0);
}
