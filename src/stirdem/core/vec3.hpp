// SPDX-License-Identifier: MIT
#pragma once

#include <cmath>

namespace stirdem {

// A 3-vector of doubles: positions, velocities, forces, torques (SI units).
struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  constexpr Vec3() = default;
  constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}

  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

constexpr Vec3 operator+(Vec3 a, const Vec3& b) {
  return a += b;
}
constexpr Vec3 operator-(Vec3 a, const Vec3& b) {
  return a -= b;
}
constexpr Vec3 operator-(const Vec3& a) {
  return {-a.x, -a.y, -a.z};
}
constexpr Vec3 operator*(Vec3 a, double s) {
  return a *= s;
}
constexpr Vec3 operator*(double s, Vec3 a) {
  return a *= s;
}
constexpr Vec3 operator/(const Vec3& a, double s) {
  return {a.x / s, a.y / s, a.z / s};
}

constexpr double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr double norm2(const Vec3& a) {
  return dot(a, a);
}
inline double norm(const Vec3& a) {
  return std::sqrt(norm2(a));
}
inline Vec3 normalized(const Vec3& a) {
  return a / norm(a);
}

// Rotation of v about the unit axis u by the angle whose cosine and sine are c and s
// (right-handed), Rodrigues' formula.
constexpr Vec3 rotate_about(const Vec3& v, const Vec3& u, double c, double s) {
  return v * c + cross(u, v) * s + u * (dot(u, v) * (1.0 - c));
}
inline Vec3 rotate_about(const Vec3& v, const Vec3& u, double angle_rad) {
  return rotate_about(v, u, std::cos(angle_rad), std::sin(angle_rad));
}

// Whether x lies in the box [lo, hi] (each component; a NaN lies in none).
inline bool inside_box(const Vec3& x, const Vec3& lo, const Vec3& hi) {
  return x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y && x.z >= lo.z && x.z <= hi.z;
}

}  // namespace stirdem
