// OpenCV peer of bench_homography.c: the median time of cv::findHomography (method 0, RANSAC,
// USAC_MAGSAC) on the same points, for the same-run ratio, and the H of one call (for the
// accuracy printed beside it). Built only when meson finds opencv4.
#include <vector>

#include <opencv2/calib3d.hpp>

#include "bench_peer.hpp"

extern "C" double bench_peer_homography(int method, size_t n, const double *x1,
                                        const double *x2, double threshold, double H[9]);

extern "C" double bench_peer_homography(int method, size_t n, const double *x1,
                                        const double *x2, double threshold, double H[9])
{
    std::vector<cv::Point2d> a(n), b(n);
    for (size_t i = 0; i < n; i++) {
        a[i] = cv::Point2d(x1[3 * i] / x1[3 * i + 2], x1[3 * i + 1] / x1[3 * i + 2]);
        b[i] = cv::Point2d(x2[3 * i] / x2[3 * i + 2], x2[3 * i + 1] / x2[3 * i + 2]);
    }
    // the robust methods at porient's defaults: confidence 0.999, up to 10^4 samples
    const int m = method == 0 ? 0 : method == 1 ? cv::RANSAC : cv::USAC_MAGSAC;
    cv::Mat G = cv::findHomography(a, b, m, threshold, cv::noArray(), 10000, 0.999);
    for (int k = 0; k < 9; k++)
        H[k] = G.empty() ? 0.0 : G.at<double>(k / 3, k % 3);
    return median_ns([&]() {
        cv::Mat Q = cv::findHomography(a, b, m, threshold, cv::noArray(), 10000, 0.999);
        (void)Q;
    });
}
