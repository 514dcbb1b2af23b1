// Generated shapes for tests and benchmarks: the subdivided icosahedron (a closed unit sphere of any size).
#pragma once

#include "model/model.h"

namespace glserve {

// The unit sphere as an icosahedron whose triangles are split in four
// `subdivisions` times (20 * 4^n triangles: 1,280 at 3, 1,310,720 at 8),
// vertices on the sphere, shared (no seams), normals = positions,
// counter-clockwise from outside.
Primitive subdividedSphere(int subdivisions);

// A model of that sphere with one white material (Ks 0.5, n 32), bounds [-1, 1]^3.
Model sphereModel(int subdivisions);

}  // namespace glserve
