// float/transform.hpp — modelling transforms in a routine's type T, as
// renderers compute them: the inverse by the adjugate over the determinant
// (Cramer), points and directions mapped, normals by the inverse transpose
// (right) or by the matrix itself (wrong under a non-uniform scale or a
// shear), and objects carried into world space (planes and halfspaces by
// the inverse transpose, a quadric as Hᵀ Q H with H the homogeneous inverse).
// Every operation is one IEEE operation in T, evaluated left to right.
#pragma once

#include <array>
#include <cmath>

#include "float/vec.hpp"

namespace graze::fp {

// x ↦ A x + b.
template <class T> struct Affine {
  T a[3][3];
  T b[3];
};

// From 12 numbers, row-major [A | b], each rounded to T.
template <class T, class U> Affine<T> affine(const U (&m)[12]) {
  Affine<T> M;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) M.a[i][j] = static_cast<T>(m[4 * i + j]);
    M.b[i] = static_cast<T>(m[4 * i + 3]);
  }
  return M;
}

template <class T> T determinant(const Affine<T>& M) {
  const auto& a = M.a;
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

// A⁻¹ = adj A / det A and −A⁻¹ b, in T (a zero or non-finite det gives
// infinities and NaNs, as the routine would).
template <class T> Affine<T> inverse(const Affine<T>& M) {
  const auto& a = M.a;
  Affine<T> R;
  const T det = determinant(M);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      R.a[i][j] = (a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]) / det;
    }
  for (int i = 0; i < 3; ++i) R.b[i] = -(R.a[i][0] * M.b[0] + R.a[i][1] * M.b[1] + R.a[i][2] * M.b[2]);
  return R;
}

template <class T> Vec3<T> linear(const Affine<T>& M, Vec3<T> v) {
  return {M.a[0][0] * v.x + M.a[0][1] * v.y + M.a[0][2] * v.z, M.a[1][0] * v.x + M.a[1][1] * v.y + M.a[1][2] * v.z,
          M.a[2][0] * v.x + M.a[2][1] * v.y + M.a[2][2] * v.z};
}
template <class T> Vec3<T> apply(const Affine<T>& M, Vec3<T> p) {
  const Vec3<T> l = linear(M, p);
  return {l.x + M.b[0], l.y + M.b[1], l.z + M.b[2]};
}
// Aᵀ v: with A = M⁻¹'s linear part, the inverse transpose of a normal.
template <class T> Vec3<T> transpose_linear(const Affine<T>& M, Vec3<T> v) {
  return {M.a[0][0] * v.x + M.a[1][0] * v.y + M.a[2][0] * v.z, M.a[0][1] * v.x + M.a[1][1] * v.y + M.a[2][1] * v.z,
          M.a[0][2] * v.x + M.a[1][2] * v.y + M.a[2][2] * v.z};
}
template <class T> Vec3<T> normalize(Vec3<T> v) {
  const T len = length(v);
  return {v.x / len, v.y / len, v.z / len};
}

// The world plane of n·y + d = 0 under M (Minv its inverse): n_w = Minvᵀ n,
// d_w = d + n·Minv_b (y = Minv x).
template <class T> std::array<T, 4> world_plane(const std::array<T, 4>& h, const Affine<T>& Minv) {
  const Vec3<T> n{h[0], h[1], h[2]};
  const Vec3<T> nw = transpose_linear(Minv, n);
  return {nw.x, nw.y, nw.z, h[3] + (n.x * Minv.b[0] + n.y * Minv.b[1] + n.z * Minv.b[2])};
}

// The world quadric of A x² + B xy + C xz + D y² + E yz + F z² + G x + H y
// + J z + K = 0 under M (Minv its inverse): Q_w = Hᵀ Q H, H = [Minv; 0 0 0 1],
// Q the symmetric 4×4 matrix of the coefficients.
template <class T> std::array<T, 10> world_quadric(const std::array<T, 10>& k, const Affine<T>& Minv) {
  const T h = T(1) / T(2);
  const T Q[4][4] = {{k[0], h * k[1], h * k[2], h * k[6]},
                     {h * k[1], k[3], h * k[4], h * k[7]},
                     {h * k[2], h * k[4], k[5], h * k[8]},
                     {h * k[6], h * k[7], h * k[8], k[9]}};
  T H[4][4] = {};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) H[i][j] = Minv.a[i][j];
    H[i][3] = Minv.b[i];
  }
  H[3][3] = 1;
  T QH[4][4], W[4][4];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) QH[i][j] = Q[i][0] * H[0][j] + Q[i][1] * H[1][j] + Q[i][2] * H[2][j] + Q[i][3] * H[3][j];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) W[i][j] = H[0][i] * QH[0][j] + H[1][i] * QH[1][j] + H[2][i] * QH[2][j] + H[3][i] * QH[3][j];
  return {W[0][0], W[0][1] + W[1][0], W[0][2] + W[2][0], W[1][1], W[1][2] + W[2][1], W[2][2],
          W[0][3] + W[3][0], W[1][3] + W[3][1], W[2][3] + W[3][2], W[3][3]};
}

// The gradient of the quadric at p.
template <class T> Vec3<T> quadric_gradient(const std::array<T, 10>& k, Vec3<T> p) {
  return {T(2) * k[0] * p.x + k[1] * p.y + k[2] * p.z + k[6], k[1] * p.x + T(2) * k[3] * p.y + k[4] * p.z + k[7],
          k[2] * p.x + k[4] * p.y + T(2) * k[5] * p.z + k[8]};
}

}  // namespace graze::fp
