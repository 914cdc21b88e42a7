// Peers of bench_one_image.c, for same-run ratios:
//  - OpenCV 4 cv::decomposeProjectionMatrix (when opencv4 is found, PORIENT_BENCH_OPENCV);
//  - a careful hand-written Eigen DLT: Hartley conditioning, the 12×12 normal matrix AᵀA
//    accumulated per point, SelfAdjointEigenSolver (when eigen3 is found, PORIENT_BENCH_EIGEN).
// Timing as bench_run: about 2 ms per sample, median of 31.
#include <cmath>

#ifdef PORIENT_BENCH_OPENCV
#include <opencv2/calib3d.hpp>
#endif
#ifdef PORIENT_BENCH_EIGEN
// Eigen 3.4's rank updates trip GCC 12's -Wmaybe-uninitialized (a false positive inside the
// library headers, which are not on a system include path here)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Dense>
#endif

#include "bench_peer.hpp"

extern "C" double bench_peer_decompose(const double *P);
extern "C" double bench_peer_dlt_eigen(size_t n, const double *x, const double *X, double *P);

// batches of up to 2^22 calls here (the other peers: 2^20)
static const size_t max_inner = size_t(1) << 22;

extern "C" double bench_peer_decompose(const double *P)
{
#ifdef PORIENT_BENCH_OPENCV
    cv::Mat Pm(3, 4, CV_64F, const_cast<double *>(P)), K, R, C;
    return median_ns([&]() { cv::decomposeProjectionMatrix(Pm, K, R, C); }, max_inner);
#else
    (void)P;
    return 0.0;
#endif
}

#ifdef PORIENT_BENCH_EIGEN
static void eigen_dlt(size_t n, const double *x, const double *X, double *Pout)
{
    // Hartley conditioning (two passes, as a careful implementation does)
    double cx = 0, cy = 0, c3[3] = {0, 0, 0};
    for (size_t i = 0; i < n; i++) {
        cx += x[3 * i] / x[3 * i + 2];
        cy += x[3 * i + 1] / x[3 * i + 2];
        for (int k = 0; k < 3; k++)
            c3[k] += X[4 * i + k] / X[4 * i + 3];
    }
    cx /= double(n); cy /= double(n);
    for (int k = 0; k < 3; k++)
        c3[k] /= double(n);
    double s2 = 0, s3 = 0;
    for (size_t i = 0; i < n; i++) {
        double u = x[3 * i] / x[3 * i + 2] - cx, v = x[3 * i + 1] / x[3 * i + 2] - cy;
        s2 += u * u + v * v;
        for (int k = 0; k < 3; k++) {
            double d = X[4 * i + k] / X[4 * i + 3] - c3[k];
            s3 += d * d;
        }
    }
    s2 = std::sqrt(2.0 * double(n) / s2);
    s3 = std::sqrt(3.0 * double(n) / s3);
    Eigen::Matrix<double, 12, 12> N = Eigen::Matrix<double, 12, 12>::Zero();
    Eigen::Matrix<double, 12, 1> r1, r2;
    for (size_t i = 0; i < n; i++) {
        double u = s2 * (x[3 * i] / x[3 * i + 2] - cx), v = s2 * (x[3 * i + 1] / x[3 * i + 2] - cy);
        Eigen::Vector4d Xc;
        for (int k = 0; k < 3; k++)
            Xc[k] = s3 * (X[4 * i + k] / X[4 * i + 3] - c3[k]);
        Xc[3] = 1;
        r1 << -Xc, Eigen::Vector4d::Zero(), u * Xc;
        r2 << Eigen::Vector4d::Zero(), -Xc, v * Xc;
        N.selfadjointView<Eigen::Lower>().rankUpdate(r1);
        N.selfadjointView<Eigen::Lower>().rankUpdate(r2);
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> es(N.selfadjointView<Eigen::Lower>());
    Eigen::Matrix<double, 12, 1> p = es.eigenvectors().col(0);
    // P = T⁻¹ Pc S
    Eigen::Matrix<double, 3, 4> Pc;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++)
            Pc(i, j) = p[4 * i + j];
    Eigen::Matrix3d Ti;
    Ti << 1 / s2, 0, cx, 0, 1 / s2, cy, 0, 0, 1;
    Eigen::Matrix4d S = Eigen::Matrix4d::Identity() * s3;
    S(3, 3) = 1;
    for (int k = 0; k < 3; k++)
        S(k, 3) = -s3 * c3[k];
    Eigen::Matrix<double, 3, 4> P = Ti * Pc * S;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++)
            Pout[4 * i + j] = P(i, j);
}
#endif

extern "C" double bench_peer_dlt_eigen(size_t n, const double *x, const double *X, double *P)
{
#ifdef PORIENT_BENCH_EIGEN
    eigen_dlt(n, x, X, P);
    return median_ns([&]() { double Q[12]; eigen_dlt(n, x, X, Q); }, max_inner);
#else
    (void)n; (void)x; (void)X; (void)P;
    return 0.0;
#endif
}
