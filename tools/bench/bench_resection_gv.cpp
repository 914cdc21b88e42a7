// OpenGV peer of bench_resection.c: absolute_pose::p3p_kneip, p3p_gao (on the same unit
// rays) and epnp (on the bearing vectors K⁻¹ x of the same pixels, formed outside the timing).
// OpenGV's transformation [R t] is the camera's pose in the world (X = R f λ + t): porient's
// R is its transpose, X0 = t. Built only when meson finds libopengv and Eigen.
#include <algorithm>
#include <cmath>
#include <vector>

#include <opengv/absolute_pose/CentralAbsoluteAdapter.hpp>
#include <opengv/absolute_pose/methods.hpp>

#include "bench_peer.hpp"

extern "C" double bench_peer_p3p_gv(int method, int n, const double *y, const double *X,
                                    const double *R, const double *C, double *fail);
extern "C" double bench_peer_pnp_gv(size_t n, const double *x, const double *X,
                                    const double K[9], double *rms);

static void pose(const opengv::transformation_t &T, double R[9], double C[3])
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            R[3 * i + j] = T(j, i);
        C[i] = T(i, 3);
    }
}

static bool close_pose(const double *R, const double *C, const double *Rt, const double *Ct)
{
    double d = 0;
    for (int k = 0; k < 9; k++)
        d = std::max(d, std::fabs(R[k] - Rt[k]));
    for (int k = 0; k < 3; k++)
        d = std::max(d, std::fabs(C[k] - Ct[k]) / 10.0);
    return d < 1e-6;
}

extern "C" double bench_peer_p3p_gv(int method, int n, const double *y, const double *X,
                                    const double *R, const double *C, double *fail)
{
    std::vector<opengv::bearingVectors_t> bv(n);
    std::vector<opengv::points_t> pts(n);
    for (int k = 0; k < n; k++)
        for (int i = 0; i < 3; i++) {
            bv[k].push_back(Eigen::Vector3d(y + 9 * k + 3 * i));
            pts[k].push_back(Eigen::Vector3d(X + 9 * k + 3 * i));
        }
    std::vector<opengv::absolute_pose::CentralAbsoluteAdapter> ad;
    ad.reserve(n);
    for (int k = 0; k < n; k++)
        ad.emplace_back(bv[k], pts[k]);
    int miss = 0;
    for (int k = 0; k < n; k++) {
        opengv::transformations_t Ts = method == 0 ? opengv::absolute_pose::p3p_kneip(ad[k])
                                                   : opengv::absolute_pose::p3p_gao(ad[k]);
        bool hit = false;
        for (const auto &T : Ts) {
            double Rs[9], Cs[3];
            pose(T, Rs, Cs);
            hit = hit || close_pose(Rs, Cs, R + 9 * k, C + 3 * k);
        }
        miss += !hit;
    }
    if (fail)
        *fail = double(miss) / n;
    int k = 0;
    return median_ns([&]() {
        volatile size_t s = method == 0 ? opengv::absolute_pose::p3p_kneip(ad[k]).size()
                                        : opengv::absolute_pose::p3p_gao(ad[k]).size();
        (void)s;
        k = (k + 1) % n;
    });
}

extern "C" double bench_peer_pnp_gv(size_t n, const double *x, const double *X,
                                    const double K[9], double *rms)
{
    opengv::bearingVectors_t bv;
    opengv::points_t pts;
    for (size_t i = 0; i < n; i++) {
        // K⁻¹ x for an upper triangular K
        double v = (x[2 * i + 1] - K[5]) / K[4];
        double u = (x[2 * i] - K[2] - K[1] * v) / K[0];
        bv.push_back(Eigen::Vector3d(u, v, 1.0).normalized());
        pts.push_back(Eigen::Vector3d(X + 3 * i));
    }
    opengv::absolute_pose::CentralAbsoluteAdapter ad(bv, pts);
    opengv::transformation_t T = opengv::absolute_pose::epnp(ad);
    double R[9], C[3], ss = 0;
    pose(T, R, C);
    for (size_t i = 0; i < n; i++) {
        double d[3], q[3];
        for (int k = 0; k < 3; k++)
            d[k] = X[3 * i + k] - C[k];
        for (int k = 0; k < 3; k++)
            q[k] = R[3 * k] * d[0] + R[3 * k + 1] * d[1] + R[3 * k + 2] * d[2];
        double du = K[0] * q[0] / q[2] + K[1] * q[1] / q[2] + K[2] - x[2 * i];
        double dv = K[4] * q[1] / q[2] + K[5] - x[2 * i + 1];
        ss += du * du + dv * dv;
    }
    if (rms)
        *rms = std::sqrt(ss / double(n));
    return median_ns([&]() {
        opengv::transformation_t Tt = opengv::absolute_pose::epnp(ad);
        (void)Tt;
    });
}
