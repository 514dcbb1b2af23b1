#version 300 es
// Edge anti-aliasing (edge_aa.frag): one line per feature edge of the drawn
// mesh, each vertex with the line's other end, so that every fragment knows
// the whole line, not only how far along it is. No depth test: the fragment
// shader tells hidden edges by the frame's depth on both sides of the line.

in vec3 a_position;  // model space: this end
in vec3 a_other;     // model space: the line's other end

uniform mat4 u_modelView;
uniform mat4 u_projection;

// The line through both ends' projections, in homogeneous clip x, y, w: a
// point of the picture at (x, y) in normalized device coordinates is on it
// where dot(v_line, (x, y, 1)) = 0. Made from the clip positions alone, it
// holds even where one end is behind the eye and GL clips the line.
flat out vec3 v_line;

void main() {
    vec4 self = u_projection * (u_modelView * vec4(a_position, 1.0));
    vec4 other = u_projection * (u_modelView * vec4(a_other, 1.0));
    v_line = cross(self.xyw, other.xyw);
    gl_Position = self;
}
