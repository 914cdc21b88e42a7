// OpenCV peer of bench_resection.c: cv::solveP3P (AP3P) on the same unit rays (K = I, the
// rays as normalised points), cv::solvePnP SQPNP and EPNP and cv::solvePnPRansac (and its
// USAC variant) on the same pixels. OpenCV's pose x_cam = R X + t: porient's R is the same,
// X0 = −Rᵀ t. Built only when meson finds opencv4.
#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "bench_peer.hpp"

extern "C" double bench_peer_p3p_cv(int n, const double *y, const double *X, const double *R,
                                    const double *C, double *fail);
extern "C" double bench_peer_pnp_cv(int method, size_t n, const double *x, const double *X,
                                    const double K[9], double *rms);
extern "C" double bench_peer_ransac_cv(int usac, size_t n, const double *x, const double *X,
                                       const double K[9], double threshold, int timed,
                                       double Rout[9], double Cout[3]);

// R (row-major) and the centre of an OpenCV rvec, tvec
static void pose(const cv::Mat &rvec, const cv::Mat &tvec, double R[9], double C[3])
{
    cv::Mat Rm;
    cv::Rodrigues(rvec, Rm);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R[3 * i + j] = Rm.at<double>(i, j);
    for (int i = 0; i < 3; i++)
        C[i] = -(R[i] * tvec.at<double>(0) + R[3 + i] * tvec.at<double>(1) +
                 R[6 + i] * tvec.at<double>(2));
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

extern "C" double bench_peer_p3p_cv(int n, const double *y, const double *X, const double *R,
                                    const double *C, double *fail)
{
    std::vector<std::vector<cv::Point3d>> obj(n);
    std::vector<std::vector<cv::Point2d>> img(n);
    for (int k = 0; k < n; k++)
        for (int i = 0; i < 3; i++) {
            const double *p = X + 9 * k + 3 * i, *r = y + 9 * k + 3 * i;
            obj[k].emplace_back(p[0], p[1], p[2]);
            img[k].emplace_back(r[0] / r[2], r[1] / r[2]);
        }
    const cv::Mat I = cv::Mat::eye(3, 3, CV_64F);
    int miss = 0;
    for (int k = 0; k < n; k++) {
        std::vector<cv::Mat> rv, tv;
        bool hit = false;
        cv::solveP3P(obj[k], img[k], I, cv::noArray(), rv, tv, cv::SOLVEPNP_AP3P);
        for (size_t s = 0; s < rv.size(); s++) {
            double Rs[9], Cs[3];
            pose(rv[s], tv[s], Rs, Cs);
            hit = hit || close_pose(Rs, Cs, R + 9 * k, C + 3 * k);
        }
        miss += !hit;
    }
    if (fail)
        *fail = double(miss) / n;
    int k = 0;
    return median_ns([&]() {
        std::vector<cv::Mat> rv, tv;
        cv::solveP3P(obj[k], img[k], I, cv::noArray(), rv, tv, cv::SOLVEPNP_AP3P);
        k = (k + 1) % n;
    });
}

static double rms_pose(const double R[9], const double C[3], size_t n, const double *x,
                       const double *X, const double K[9])
{
    double ss = 0;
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
    return std::sqrt(ss / double(n));
}

extern "C" double bench_peer_pnp_cv(int method, size_t n, const double *x, const double *X,
                                    const double K[9], double *rms)
{
    std::vector<cv::Point3d> obj(n);
    std::vector<cv::Point2d> img(n);
    for (size_t i = 0; i < n; i++) {
        obj[i] = cv::Point3d(X[3 * i], X[3 * i + 1], X[3 * i + 2]);
        img[i] = cv::Point2d(x[2 * i], x[2 * i + 1]);
    }
    cv::Mat Km(3, 3, CV_64F);
    for (int i = 0; i < 9; i++)
        Km.at<double>(i / 3, i % 3) = K[i];
    const int flag = method == 0 ? cv::SOLVEPNP_SQPNP : cv::SOLVEPNP_EPNP;
    cv::Mat rv, tv;
    cv::solvePnP(obj, img, Km, cv::noArray(), rv, tv, false, flag);
    double R[9], C[3];
    pose(rv, tv, R, C);
    if (rms)
        *rms = rms_pose(R, C, n, x, X, K);
    return median_ns([&]() {
        cv::Mat r, t;
        cv::solvePnP(obj, img, Km, cv::noArray(), r, t, false, flag);
    });
}

// timed: the median ns of the call (and its pose); else one call, 1 if it found a pose,
// −1 if not
extern "C" double bench_peer_ransac_cv(int usac, size_t n, const double *x, const double *X,
                                       const double K[9], double threshold, int timed,
                                       double Rout[9], double Cout[3])
{
    std::vector<cv::Point3d> obj(n);
    std::vector<cv::Point2d> img(n);
    for (size_t i = 0; i < n; i++) {
        obj[i] = cv::Point3d(X[3 * i], X[3 * i + 1], X[3 * i + 2]);
        img[i] = cv::Point2d(x[2 * i], x[2 * i + 1]);
    }
    cv::Mat Km(3, 3, CV_64F);
    for (int i = 0; i < 9; i++)
        Km.at<double>(i / 3, i % 3) = K[i];
    cv::UsacParams up;
    up.threshold = threshold;
    up.confidence = 0.999;
    up.maxIterations = 10000;
    auto once = [&](cv::Mat &rv, cv::Mat &tv) {
        std::vector<int> inl;
        if (usac)
            return cv::solvePnPRansac(obj, img, Km, cv::noArray(), rv, tv, inl, up);
        return cv::solvePnPRansac(obj, img, Km, cv::noArray(), rv, tv, false, 10000,
                                  float(threshold), 0.999, inl, cv::SOLVEPNP_ITERATIVE);
    };
    cv::Mat rv, tv;
    bool ok = once(rv, tv);
    if (ok && !rv.empty())
        pose(rv, tv, Rout, Cout);
    if (!timed)
        return ok && !rv.empty() ? 1.0 : -1.0;
    std::vector<double> t(11);
    for (double &v : t) {
        auto t0 = std::chrono::steady_clock::now();
        cv::Mat r, tt;
        once(r, tt);
        v = elapsed_ns(t0);
    }
    std::sort(t.begin(), t.end());
    return t[5];
}
