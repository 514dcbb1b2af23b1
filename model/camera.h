// The camera: a unit quaternion in double, the paper's drag/zoom mapping, pan, and the matrices.
#pragma once

#include <optional>

#include <glm/glm.hpp>

#include "bounds.h"

namespace glserve {

// A rotation as a unit quaternion (w, x, y, z), kept in double and renormalized after every step.
struct Quat {
    double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
    friend bool operator==(const Quat&, const Quat&) = default;
};

Quat multiply(const Quat& a, const Quat& b);
double norm(const Quat& q);
// Unit quaternion of q; q must have a norm above 1e-12 (callers validate first).
Quat normalized(const Quat& q);
// Rotation by `degrees` about a unit axis; the angle is reduced modulo 360 first.
Quat axisAngle(const glm::dvec3& axis, double degrees);
glm::dmat3 rotationMatrix(const Quat& q);

// Tait-Bryan angles for scripts: rotation = Ry(yaw) * Rx(pitch) * Rz(roll), degrees.
struct YawPitchRoll {
    double yaw = 0.0, pitch = 0.0, roll = 0.0;
};
Quat fromYawPitchRoll(const YawPitchRoll& angles);
YawPitchRoll toYawPitchRoll(const Quat& q);  // pitch in [-90, 90], yaw and roll in (-180, 180]

// The absolute view state a client holds and sends back (X-View).
struct View {
    Quat orientation;             // model rotation in front of the eye; identity shows the front face
    double distance = 8.0;        // eye to model center, along -Z
    double fovDegrees = 45.0;     // vertical field of view
    glm::dvec2 offset{0.0, 0.0};  // eye-space shift of the model, x right, y up
    friend bool operator==(const View&, const View&) = default;
};

// How far the eye may be from the model center: never inside the bounding
// sphere (the eye would enter the model), never so far the model is a speck.
// A model with a surface to stop the eye uses collidingDistanceRange instead
// (model/view_collision.h).
struct DistanceRange {
    double min, max;
};
DistanceRange distanceRange(const Bounds& bounds);

// The paper's mouse drag: dx/10 degrees about the eye's Y, dy/10 about its X,
// orientation' = Ry(dx/10) * Rx(dy/10) * orientation.
View applyDrag(View view, double dxPixels, double dyPixels);
// The paper's PgUp/PgDn: distance += step (PgUp -0.1, PgDn +0.1), clamped.
View applyZoom(View view, double step, const DistanceRange& range);
// A drag in pixels that moves the model with the pointer at its distance;
// the offset is clamped so the model center stays within reach of the frame.
View applyPan(View view, double dxPixels, double dyPixels, int heightPixels);
// Clamps distance and offset into their ranges (used for any view a client
// sends); the distance into `range` when given, else distanceRange(bounds).
View clampView(View view, const Bounds& bounds, int widthPixels, int heightPixels,
               const std::optional<DistanceRange>& range = std::nullopt);

// Where the eye is in model space: center - R^T * (offset, -distance).
glm::dvec3 eyePosition(const View& view, const Bounds& bounds);

// The distance at which a sphere of the bounds' radius just fills the vertical
// field of view: a model's default view.distance (the house keeps the paper's 8).
// Here, below the server, so that the reference frames a model as a request does.
double framingDistance(const Bounds& bounds, double fovDegrees);

// Everything the renderers need from the camera, in double.
struct CameraMatrices {
    glm::dmat4 modelView{1.0};    // model space -> eye space
    glm::dmat4 projection{1.0};   // eye space -> clip space
    glm::dmat3 normalMatrix{1.0}; // inverse-transpose of modelView's upper 3x3
    double nearPlane = 0.1;
    double farPlane = 100.0;
};

// p_eye = translate(offset, -distance) * rotate(orientation) * (p - center);
// near and far are fitted to the bounding sphere at this distance. Given the
// eye's distance to the model's surface (SurfaceBvh::distance), the near plane
// also follows the surface, as close as nothing in the frustum is cut, so
// depth keeps its precision with the eye next to a face.
CameraMatrices cameraMatrices(const View& view, const Bounds& bounds, double aspect,
                              std::optional<double> surfaceDistance = std::nullopt);

}  // namespace glserve
