// OpenCV peer of bench_two_images.c: the median time of cv::findFundamentalMat
// (FM_7POINT / FM_8POINT) on the same points, for the same-run ratio. Built only when
// meson finds opencv4.
#include <vector>

#include <opencv2/calib3d.hpp>

#include "bench_peer.hpp"

extern "C" double bench_peer_fundamental(int method, size_t n, const double *x1,
                                         const double *x2);

extern "C" double bench_peer_fundamental(int method, size_t n, const double *x1,
                                         const double *x2)
{
    std::vector<cv::Point2d> a(n), b(n);
    for (size_t i = 0; i < n; i++) {
        a[i] = cv::Point2d(x1[3 * i] / x1[3 * i + 2], x1[3 * i + 1] / x1[3 * i + 2]);
        b[i] = cv::Point2d(x2[3 * i] / x2[3 * i + 2], x2[3 * i + 1] / x2[3 * i + 2]);
    }
    const int m = method == 7 ? cv::FM_7POINT : cv::FM_8POINT;
    return median_ns([&]() { cv::Mat F = cv::findFundamentalMat(a, b, m); (void)F; });
}
