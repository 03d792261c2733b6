#pragma once
// Fixed-size 3-vectors and 3x3 matrices for use inside kernels (registers, no allocation).
#include <tlsph/KokkosCompat.hpp>

namespace tlsph
{
struct Vec3
{
    double v[3] = {0.0, 0.0, 0.0};
    KOKKOS_INLINE_FUNCTION double& operator[](int i) { return v[i]; }
    KOKKOS_INLINE_FUNCTION double operator[](int i) const { return v[i]; }
};

struct Mat3
{
    double a[3][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    KOKKOS_INLINE_FUNCTION double& operator()(int i, int j) { return a[i][j]; }
    KOKKOS_INLINE_FUNCTION double operator()(int i, int j) const { return a[i][j]; }

    KOKKOS_INLINE_FUNCTION static Mat3 identity()
    {
        Mat3 m;
        m.a[0][0] = m.a[1][1] = m.a[2][2] = 1.0;
        return m;
    }
};

KOKKOS_INLINE_FUNCTION double dot(Vec3 const& x, Vec3 const& y)
{
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
}

KOKKOS_INLINE_FUNCTION double norm(Vec3 const& x) { return math::sqrt(dot(x, x)); }

KOKKOS_INLINE_FUNCTION Mat3 operator+(Mat3 const& x, Mat3 const& y)
{
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r(i, j) = x(i, j) + y(i, j);
    return r;
}

KOKKOS_INLINE_FUNCTION Mat3 operator-(Mat3 const& x, Mat3 const& y)
{
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r(i, j) = x(i, j) - y(i, j);
    return r;
}

KOKKOS_INLINE_FUNCTION Mat3 operator*(double s, Mat3 const& x)
{
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r(i, j) = s * x(i, j);
    return r;
}

KOKKOS_INLINE_FUNCTION Mat3 operator*(Mat3 const& x, Mat3 const& y)
{
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r(i, j) = x(i, 0) * y(0, j) + x(i, 1) * y(1, j) + x(i, 2) * y(2, j);
    return r;
}

// w s for a skew w (w(a, a) = 0, w(b, a) = -w(a, b); its upper triangle is read): the product
// without the zero diagonal's terms.
KOKKOS_INLINE_FUNCTION Mat3 spinProduct(Mat3 const& w, Mat3 const& s)
{
    Mat3 r;
    for (int j = 0; j < 3; ++j)
    {
        r(0, j) = w(0, 1) * s(1, j) + w(0, 2) * s(2, j);
        r(1, j) = -w(0, 1) * s(0, j) + w(1, 2) * s(2, j);
        r(2, j) = -w(0, 2) * s(0, j) - w(1, 2) * s(1, j);
    }
    return r;
}

KOKKOS_INLINE_FUNCTION Vec3 operator*(Mat3 const& x, Vec3 const& y)
{
    Vec3 r;
    for (int i = 0; i < 3; ++i)
        r[i] = x(i, 0) * y[0] + x(i, 1) * y[1] + x(i, 2) * y[2];
    return r;
}

KOKKOS_INLINE_FUNCTION Mat3 transpose(Mat3 const& x)
{
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r(i, j) = x(j, i);
    return r;
}

KOKKOS_INLINE_FUNCTION double trace(Mat3 const& x) { return x(0, 0) + x(1, 1) + x(2, 2); }

KOKKOS_INLINE_FUNCTION double ddot(Mat3 const& x, Mat3 const& y)
{
    double s = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            s += x(i, j) * y(i, j);
    return s;
}

KOKKOS_INLINE_FUNCTION double det(Mat3 const& m)
{
    return m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
           m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
           m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
}

// The cofactor matrix cof(m) = det(m) m^-T: the first Piola-Kirchhoff stress of a Cauchy stress
// sigma is P = J sigma F^-T = sigma cof(F), with no division.
KOKKOS_INLINE_FUNCTION Mat3 cofactor(Mat3 const& m)
{
    Mat3 r;
    r(0, 0) = m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
    r(1, 0) = m(0, 2) * m(2, 1) - m(0, 1) * m(2, 2);
    r(2, 0) = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
    r(0, 1) = m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2);
    r(1, 1) = m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0);
    r(2, 1) = m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2);
    r(0, 2) = m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0);
    r(1, 2) = m(0, 1) * m(2, 0) - m(0, 0) * m(2, 1);
    r(2, 2) = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
    return r;
}

// Closed-form inverse by the adjugate, cof(m)^T / d. The caller checks d = det(m) != 0.
KOKKOS_INLINE_FUNCTION Mat3 inverse(Mat3 const& m, double d)
{
    return (1.0 / d) * transpose(cofactor(m));
}

KOKKOS_INLINE_FUNCTION Mat3 inverse(Mat3 const& m) { return inverse(m, det(m)); }

KOKKOS_INLINE_FUNCTION Mat3 symmetricPart(Mat3 const& x) { return 0.5 * (x + transpose(x)); }
KOKKOS_INLINE_FUNCTION Mat3 skewPart(Mat3 const& x) { return 0.5 * (x - transpose(x)); }

KOKKOS_INLINE_FUNCTION Mat3 deviator(Mat3 const& x)
{
    Mat3 r = x;
    double const p = trace(x) / 3.0;
    r(0, 0) -= p;
    r(1, 1) -= p;
    r(2, 2) -= p;
    return r;
}

// Largest eigenvalue of a symmetric 3x3 matrix (the maximum principal stress of a Cauchy
// stress), by the closed-form trigonometric solution of the characteristic cubic (Smith 1961):
// with q = tr(A)/3, p = sqrt(|A - qI|^2 / 6), r = det((A - qI)/p)/2 = cos(3 phi), the largest
// root is q + 2 p cos(phi). Only the symmetric part of x is read. Accurate to round-off for a
// distinct largest eigenvalue; when the two largest coincide (r = -1) the error is ~1e-8 p.
KOKKOS_INLINE_FUNCTION double maxEigenvalueSymmetric(Mat3 const& x)
{
    Mat3 const a = symmetricPart(x);
    double const q = trace(a) / 3.0;
    double const off = a(0, 1) * a(0, 1) + a(0, 2) * a(0, 2) + a(1, 2) * a(1, 2);
    double const d0 = a(0, 0) - q, d1 = a(1, 1) - q, d2 = a(2, 2) - q;
    double const p2 = d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * off;
    if (!(p2 > 1.0e-30 * (q * q + 1.0e-300)))
        return q; // a multiple of the identity (to round-off)
    double const p = math::sqrt(p2 / 6.0);
    Mat3 b = a;
    b(0, 0) -= q;
    b(1, 1) -= q;
    b(2, 2) -= q;
    double r = det((1.0 / p) * b) / 2.0;
    r = r < -1.0 ? -1.0 : (r > 1.0 ? 1.0 : r);
    double const phi = math::atan2(math::sqrt(1.0 - r * r), r) / 3.0;
    return q + 2.0 * p * math::cos(phi);
}

// Load / store a 3x3 tensor from a View<double*[3][3]> row.
template <class View>
KOKKOS_INLINE_FUNCTION Mat3 loadTensor(View const& v, int i)
{
    Mat3 r;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            r(a, b) = v(i, a, b);
    return r;
}

template <class View>
KOKKOS_INLINE_FUNCTION void storeTensor(View const& v, int i, Mat3 const& m)
{
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            v(i, a, b) = m(a, b);
}

template <class View>
KOKKOS_INLINE_FUNCTION Vec3 loadVector(View const& v, int i)
{
    Vec3 r;
    r[0] = v(i, 0);
    r[1] = v(i, 1);
    r[2] = v(i, 2);
    return r;
}

template <class View>
KOKKOS_INLINE_FUNCTION void storeVector(View const& v, int i, Vec3 const& x)
{
    v(i, 0) = x[0];
    v(i, 1) = x[1];
    v(i, 2) = x[2];
}
} // namespace tlsph
