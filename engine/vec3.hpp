// Minimal 3-vector arithmetic on plain arrays for the engine's loops.
#pragma once

#include <cmath>

namespace hmps::vec3 {

inline double dot(const double* a, const double* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline void cross(const double* a, const double* b, double* out) {
    const double x = a[1] * b[2] - a[2] * b[1];
    const double y = a[2] * b[0] - a[0] * b[2];
    const double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x, out[1] = y, out[2] = z;
}

inline double norm(const double* a) {
    return std::sqrt(dot(a, a));
}

// Rotates v in place about the unit axis by angle (Rodrigues' formula).
inline void rotate(double* v, const double* axis, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    double axv[3];
    cross(axis, v, axv);
    const double along = dot(axis, v) * (1.0 - c);
    for (int k = 0; k < 3; ++k)
        v[k] = v[k] * c + axv[k] * s + axis[k] * along;
}

// Two unit vectors e1, e2 perpendicular to the unit vector d with (e1, e2, d) right-handed:
// any such pair (tangent bases only need one).
inline void perpendicular_pair(const double* d, double* e1, double* e2) {
    const double x_axis[3] = {1, 0, 0}, y_axis[3] = {0, 1, 0};
    const double* seed = std::fabs(d[0]) < 0.9 ? x_axis : y_axis;
    const double along = dot(seed, d);
    for (int k = 0; k < 3; ++k)
        e1[k] = seed[k] - along * d[k];
    const double length = norm(e1);
    for (int k = 0; k < 3; ++k)
        e1[k] /= length;
    cross(d, e1, e2);
}

} // namespace hmps::vec3
