// OpenGV peer of bench_relative.c: relative_pose::fivept_stewenius and fivept_nister on the
// same five bearing-vector correspondences. Built only when meson finds libopengv and
// Eigen. OpenGV's E = skew(t) R with t the position of viewpoint 2 in viewpoint 1 and R
// from viewpoint 2 to 1 — porient's E = S(T) R^T exactly (f1^T E f2 = 0).
#include <algorithm>
#include <cmath>
#include <vector>

#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "bench_peer.hpp"

extern "C" double bench_peer_fivept_gv(int method, int nsets, const double *n1,
                                       const double *n2, const double *E, double *acc);

static double dist(const Eigen::Matrix3d &A, const double *E)
{
    double na = A.norm(), nb = 0, dp = 0, dm = 0;
    for (int i = 0; i < 9; i++)
        nb += E[i] * E[i];
    nb = std::sqrt(nb);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double a = A(i, j) / na, b = E[3 * i + j] / nb;
            dp += (a - b) * (a - b);
            dm += (a + b) * (a + b);
        }
    return std::sqrt(std::min(dp, dm));
}

extern "C" double bench_peer_fivept_gv(int method, int nsets, const double *n1,
                                       const double *n2, const double *E, double *acc)
{
    std::vector<opengv::bearingVectors_t> f1(nsets), f2(nsets);
    for (int k = 0; k < nsets; k++)
        for (int i = 0; i < 5; i++) {
            Eigen::Vector3d a(n1 + 15 * k + 3 * i), b(n2 + 15 * k + 3 * i);
            f1[k].push_back(a.normalized());
            f2[k].push_back(b.normalized());
        }
    std::vector<opengv::relative_pose::CentralRelativeAdapter> ad;
    for (int k = 0; k < nsets; k++)
        ad.emplace_back(f1[k], f2[k]);
    std::vector<double> best(nsets, 1.0);
    for (int k = 0; k < nsets; k++) {
        if (method == 0) {
            opengv::complexEssentials_t Es = opengv::relative_pose::fivept_stewenius(ad[k]);
            for (const auto &Ec : Es) {
                Eigen::Matrix3d Er = Ec.real();
                if (Ec.imag().norm() < 1e-8 * Er.norm())
                    best[k] = std::min(best[k], dist(Er, E + 9 * k));
            }
        } else {
            opengv::essentials_t Es = opengv::relative_pose::fivept_nister(ad[k]);
            for (const auto &Er : Es)
                best[k] = std::min(best[k], dist(Er, E + 9 * k));
        }
    }
    std::sort(best.begin(), best.end());
    if (acc)
        *acc = best[nsets / 2];
    int k = 0;
    return median_ns([&]() {
        if (method == 0) {
            volatile size_t s = opengv::relative_pose::fivept_stewenius(ad[k]).size();
            (void)s;
        } else {
            volatile size_t s = opengv::relative_pose::fivept_nister(ad[k]).size();
            (void)s;
        }
        k = (k + 1) % nsets;
    });
}
