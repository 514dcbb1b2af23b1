// The Phong illumination model of the paper, shared by phong.frag (per
// fragment) and gouraud.vert (per vertex). Spliced in where a shader says
// `#pragma include "lighting.glsl"`. All vectors are in eye space.

uniform vec3 u_lightPosition;     // point light, eye space
uniform vec3 u_lightAmbient;      // Ia
uniform vec3 u_lightDiffuse;      // Id
uniform vec3 u_lightSpecular;     // Is
uniform vec3 u_materialAmbient;   // Ka
uniform vec3 u_materialDiffuse;   // Kd
uniform vec3 u_materialSpecular;  // Ks
uniform float u_shininess;        // n, >= 0
// The primitive has vertex colours: the tint comes from them. Else it is
// exactly white (an interpolated constant 1 need not be 1 to the last bit).
uniform bool u_vertexColors;

// Divides by the largest component first, so that a light at 1e30 does not
// overflow dot(v, v) to inf, and returns `fallback` for a zero (or non-finite)
// vector instead of the NaN that normalize(vec3(0)) gives.
vec3 safeNormalize(vec3 v, vec3 fallback) {
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if (!(m > 0.0) || isinf(m)) return fallback;
    v /= m;
    return v * inversesqrt(dot(v, v));
}

// max(R.V, 0)^n with x^0 = 1: pow(0, 0) is undefined in GLSL, and pow(0, n)
// goes through log2(0).
float specularWeight(float rDotV, float shininess) {
    if (shininess == 0.0) return 1.0;
    return rDotV > 0.0 ? pow(rDotV, shininess) : 0.0;
}

// Ia*Ka*c + Id*Kd*c*max(N.L, 0) + Is*Ks*max(R.V, 0)^n, the specular term only
// where N.L > 0 (else a highlight leaks through the back of the face); c is
// the vertex colour (white where a model has none), a per-vertex tint of the
// material's ambient and diffuse colours.
vec3 phongLighting(vec3 position, vec3 normal, vec3 tint) {
    vec3 n = normal;  // unit, from the caller
    // A light exactly on the surface has no direction: treat it as head-on.
    vec3 l = safeNormalize(u_lightPosition - position, n);
    vec3 v = safeNormalize(-position, vec3(0.0, 0.0, 1.0));
    float nDotL = dot(n, l);
    vec3 color = u_lightAmbient * u_materialAmbient * tint;
    if (nDotL > 0.0) {
        color += u_lightDiffuse * u_materialDiffuse * tint * nDotL;
        vec3 r = reflect(-l, n);
        color += u_lightSpecular * u_materialSpecular * specularWeight(dot(r, v), u_shininess);
    }
    return color;
}
