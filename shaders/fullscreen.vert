#version 300 es
// One triangle that covers the viewport, made from gl_VertexID alone (no
// attributes): the post-process passes (msaa_resolve, fxaa, downsample) draw it.
// Vertices 0, 1, 2 land at (-1, -1), (3, -1), (-1, 3): the viewport's square
// is inside, and no diagonal seam crosses it as with two triangles.
// The shader resolve compiles this with "#version 310 es" (GLSL ES needs one
// version across a program's stages).

void main() {
    vec2 corner = vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0;
    gl_Position = vec4(corner, 0.0, 1.0);
}
