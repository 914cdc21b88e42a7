// OpenCV peers of bench_relative.c: cv::findEssentialMat on five calibrated points (with
// exactly five points OpenCV's RANSAC runs the five-point kernel once) and
// cv::triangulatePoints on 1000 points. Built only when meson finds opencv4.
// OpenCV's E is the transpose of porient's (x2^T E_cv x1 = 0): compared transposed.
#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "bench_peer.hpp"

extern "C" double bench_peer_essential_cv(int nsets, const double *n1, const double *n2,
                                          const double *E, double *acc);
extern "C" double bench_peer_triangulate_cv(size_t n, const double P1[12],
                                            const double P2[12], const double *x1,
                                            const double *x2, double *err);

static double dist_t(const double *Ecv, const double *E)
{
    // scale-free distance between Ecv^T and E
    double na = 0, nb = 0, dp = 0, dm = 0;
    for (int i = 0; i < 9; i++) {
        na += Ecv[i] * Ecv[i];
        nb += E[i] * E[i];
    }
    na = std::sqrt(na);
    nb = std::sqrt(nb);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double a = Ecv[3 * j + i] / na, b = E[3 * i + j] / nb;
            dp += (a - b) * (a - b);
            dm += (a + b) * (a + b);
        }
    return std::sqrt(std::min(dp, dm));
}

extern "C" double bench_peer_essential_cv(int nsets, const double *n1, const double *n2,
                                          const double *E, double *acc)
{
    std::vector<std::vector<cv::Point2d>> a(nsets), b(nsets);
    for (int k = 0; k < nsets; k++)
        for (int i = 0; i < 5; i++) {
            const double *p = n1 + 15 * k + 3 * i, *q = n2 + 15 * k + 3 * i;
            a[k].push_back(cv::Point2d(p[0] / p[2], p[1] / p[2]));
            b[k].push_back(cv::Point2d(q[0] / q[2], q[1] / q[2]));
        }
    std::vector<double> best(nsets, 1.0);
    for (int k = 0; k < nsets; k++) {
        cv::Mat Es = cv::findEssentialMat(a[k], b[k], 1.0, cv::Point2d(0, 0), cv::RANSAC,
                                          0.999, 1e-3);
        for (int r = 0; r + 3 <= Es.rows; r += 3) {
            cv::Mat e = Es.rowRange(r, r + 3).clone();
            best[k] = std::min(best[k], dist_t(e.ptr<double>(), E + 9 * k));
        }
    }
    std::sort(best.begin(), best.end());
    if (acc)
        *acc = best[nsets / 2];
    int k = 0;
    return median_ns([&]() {
        cv::Mat Es = cv::findEssentialMat(a[k], b[k], 1.0, cv::Point2d(0, 0), cv::RANSAC,
                                          0.999, 1e-3);
        k = (k + 1) % nsets;
    });
}

extern "C" double bench_peer_triangulate_cv(size_t n, const double P1[12],
                                            const double P2[12], const double *x1,
                                            const double *x2, double *err)
{
    cv::Mat A(3, 4, CV_64F), B(3, 4, CV_64F), p1(2, (int)n, CV_64F), p2(2, (int)n, CV_64F), X;
    for (int i = 0; i < 12; i++) {
        A.at<double>(i / 4, i % 4) = P1[i];
        B.at<double>(i / 4, i % 4) = P2[i];
    }
    for (size_t i = 0; i < n; i++) {
        p1.at<double>(0, (int)i) = x1[3 * i] / x1[3 * i + 2];
        p1.at<double>(1, (int)i) = x1[3 * i + 1] / x1[3 * i + 2];
        p2.at<double>(0, (int)i) = x2[3 * i] / x2[3 * i + 2];
        p2.at<double>(1, (int)i) = x2[3 * i + 1] / x2[3 * i + 2];
    }
    if (err) {
        // reprojection RMS (pixels) of OpenCV's points, for the accuracy comparison
        cv::triangulatePoints(A, B, p1, p2, X);
        double ss = 0;
        for (size_t i = 0; i < n; i++) {
            double Xh[4];
            for (int k = 0; k < 4; k++)
                Xh[k] = X.at<double>(k, (int)i);
            for (int c = 0; c < 2; c++) {
                const double *P = c == 0 ? P1 : P2;
                const cv::Mat &pt = c == 0 ? p1 : p2;
                double u[3];
                for (int r = 0; r < 3; r++)
                    u[r] = P[4 * r] * Xh[0] + P[4 * r + 1] * Xh[1] + P[4 * r + 2] * Xh[2] +
                           P[4 * r + 3] * Xh[3];
                double du = u[0] / u[2] - pt.at<double>(0, (int)i);
                double dv = u[1] / u[2] - pt.at<double>(1, (int)i);
                ss += du * du + dv * dv;
            }
        }
        *err = std::sqrt(ss / (2.0 * (double)n));
    }
    return median_ns([&]() { cv::triangulatePoints(A, B, p1, p2, X); });
}
