#include "camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace glserve {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Reduce first: sin(1e11 degrees) in radians would lose every digit.
double reducedDegrees(double degrees) {
    double r = std::fmod(degrees, 360.0);
    if (r > 180.0) r -= 360.0;
    if (r <= -180.0) r += 360.0;
    return r;
}

double maxOffset(const View& view, int width, int height, double radius) {
    const double halfHeight = view.distance * std::tan(view.fovDegrees * kDegToRad * 0.5);
    const double aspect = height > 0 ? static_cast<double>(width) / height : 1.0;
    return halfHeight * std::max(aspect, 1.0) + radius;
}

}  // namespace

Quat multiply(const Quat& a, const Quat& b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

double norm(const Quat& q) { return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z); }

Quat normalized(const Quat& q) {
    const double n = norm(q);
    // Keep w >= 0: q and -q are the same rotation, and one canonical sign
    // lets equal views print equal X-View strings.
    const double s = (q.w < 0.0 ? -1.0 : 1.0) / n;
    return {q.w * s, q.x * s, q.y * s, q.z * s};
}

Quat axisAngle(const glm::dvec3& axis, double degrees) {
    const double half = reducedDegrees(degrees) * kDegToRad * 0.5;
    const double s = std::sin(half);
    return {std::cos(half), axis.x * s, axis.y * s, axis.z * s};
}

glm::dmat3 rotationMatrix(const Quat& q) {
    const double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
    const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    const double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    // glm is column-major: m[column][row].
    glm::dmat3 m;
    m[0] = {1 - 2 * (yy + zz), 2 * (xy + wz), 2 * (xz - wy)};
    m[1] = {2 * (xy - wz), 1 - 2 * (xx + zz), 2 * (yz + wx)};
    m[2] = {2 * (xz + wy), 2 * (yz - wx), 1 - 2 * (xx + yy)};
    return m;
}

Quat fromYawPitchRoll(const YawPitchRoll& a) {
    const Quat yaw = axisAngle({0, 1, 0}, a.yaw);
    const Quat pitch = axisAngle({1, 0, 0}, a.pitch);
    const Quat roll = axisAngle({0, 0, 1}, a.roll);
    return normalized(multiply(multiply(yaw, pitch), roll));
}

YawPitchRoll toYawPitchRoll(const Quat& q) {
    const glm::dmat3 m = rotationMatrix(q);
    auto at = [&](int row, int col) { return m[col][row]; };
    // R = Ry(a) Rx(b) Rz(c): R[1][2] = -sin b, R[0][2] = sin a cos b, R[2][2] = cos a cos b,
    // R[1][0] = cos b sin c, R[1][1] = cos b cos c.
    const double sinPitch = std::clamp(-at(1, 2), -1.0, 1.0);
    YawPitchRoll out;
    out.pitch = std::asin(sinPitch) / kDegToRad;
    if (std::abs(sinPitch) < 1.0 - 1e-12) {
        out.yaw = std::atan2(at(0, 2), at(2, 2)) / kDegToRad;
        out.roll = std::atan2(at(1, 0), at(1, 1)) / kDegToRad;
    } else {  // gimbal lock: yaw and roll share one axis; put it all in yaw
        out.yaw = std::atan2(-at(2, 0), at(0, 0)) / kDegToRad;
        out.roll = 0.0;
    }
    return out;
}

DistanceRange distanceRange(const Bounds& bounds) {
    const double r = std::max(bounds.radius(), 1e-9);
    return {r * 1.02, r * 100.0};
}

View applyDrag(View view, double dxPixels, double dyPixels) {
    const Quat turn = multiply(axisAngle({0, 1, 0}, dxPixels / 10.0), axisAngle({1, 0, 0}, dyPixels / 10.0));
    view.orientation = normalized(multiply(turn, view.orientation));
    return view;
}

View applyZoom(View view, double step, const DistanceRange& range) {
    view.distance = std::clamp(view.distance + step, range.min, range.max);
    return view;
}

View applyPan(View view, double dxPixels, double dyPixels, int heightPixels) {
    // One pixel spans 2 d tan(fov/2) / height eye-space units at the model's distance.
    const double unitsPerPixel =
        2.0 * view.distance * std::tan(view.fovDegrees * kDegToRad * 0.5) / std::max(heightPixels, 1);
    view.offset += glm::dvec2(dxPixels, -dyPixels) * unitsPerPixel;  // pixel y grows downwards
    return view;
}

View clampView(View view, const Bounds& bounds, int widthPixels, int heightPixels, const std::optional<DistanceRange>& range) {
    const DistanceRange distances = range.value_or(distanceRange(bounds));
    view.distance = std::clamp(view.distance, distances.min, distances.max);
    const double limit = maxOffset(view, widthPixels, heightPixels, bounds.radius());
    view.offset = glm::clamp(view.offset, glm::dvec2(-limit), glm::dvec2(limit));
    view.orientation = normalized(view.orientation);
    return view;
}

double framingDistance(const Bounds& bounds, double fovDegrees) {
    return bounds.radius() / std::sin(fovDegrees * std::numbers::pi / 360.0);  // the expression the server had: same bits
}

glm::dvec3 eyePosition(const View& view, const Bounds& bounds) {
    return bounds.center() - glm::transpose(rotationMatrix(view.orientation)) * glm::dvec3(view.offset, -view.distance);
}

CameraMatrices cameraMatrices(const View& view, const Bounds& bounds, double aspect, std::optional<double> surfaceDistance) {
    CameraMatrices out;
    const glm::dmat3 r = rotationMatrix(view.orientation);
    const glm::dvec3 t = glm::dvec3(view.offset, -view.distance) - r * bounds.center();
    out.modelView = glm::dmat4(glm::dvec4(r[0], 0.0), glm::dvec4(r[1], 0.0), glm::dvec4(r[2], 0.0),
                               glm::dvec4(t, 1.0));
    out.normalMatrix = glm::transpose(glm::inverse(glm::dmat3(out.modelView)));

    // The model lies within [distance - radius, distance + radius] along -Z;
    // fit the depth range to that so 24-bit depth keeps its precision at any zoom.
    const double radius = std::max(bounds.radius(), 1e-9);
    const double sphereNear = view.distance - radius * 1.01;
    if (surfaceDistance) {
        // Every point of the surface is at least surfaceDistance from the eye,
        // so a point in the frustum is at least that times the cosine of the
        // frustum's corner ray deep.
        const double tanHalf = std::tan(view.fovDegrees * kDegToRad * 0.5);
        const double cosCorner = 1.0 / std::sqrt(1.0 + tanHalf * tanHalf * (1.0 + aspect * aspect));
        out.nearPlane = std::max({sphereNear, *surfaceDistance * cosCorner * 0.99, radius * 1e-7});
    } else {
        out.nearPlane = std::max(sphereNear, view.distance * 1e-3);
    }
    out.farPlane = view.distance + radius * 1.01;
    const double f = 1.0 / std::tan(view.fovDegrees * kDegToRad * 0.5);
    const double n = out.nearPlane, fa = out.farPlane;
    out.projection = glm::dmat4(0.0);
    out.projection[0][0] = f / aspect;
    out.projection[1][1] = f;
    out.projection[2][2] = (fa + n) / (n - fa);
    out.projection[2][3] = -1.0;
    out.projection[3][2] = 2.0 * fa * n / (n - fa);
    return out;
}

}  // namespace glserve
