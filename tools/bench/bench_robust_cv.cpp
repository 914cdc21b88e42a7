// OpenCV peer of bench_robust.c: cv::findFundamentalMat(USAC_MAGSAC, 1 px, 0.999, 10000) on
// the same matches, the median time, its F (transposed to porient's x1ᵀ F x2 = 0) and its
// inlier mask for the same-run ratio and accuracy. Built only when meson finds opencv4.
#include <algorithm>
#include <chrono>
#include <vector>

#include <opencv2/calib3d.hpp>

extern "C" double bench_peer_magsac(size_t n, const double *x1, const double *x2, double F[9],
                                    unsigned char *mask);

extern "C" double bench_peer_magsac(size_t n, const double *x1, const double *x2, double F[9],
                                    unsigned char *mask)
{
    std::vector<cv::Point2d> a(n), b(n);
    for (size_t i = 0; i < n; i++) {
        a[i] = cv::Point2d(x1[3 * i] / x1[3 * i + 2], x1[3 * i + 1] / x1[3 * i + 2]);
        b[i] = cv::Point2d(x2[3 * i] / x2[3 * i + 2], x2[3 * i + 1] / x2[3 * i + 2]);
    }
    cv::Mat m;
    cv::Mat Fcv = cv::findFundamentalMat(a, b, cv::USAC_MAGSAC, 1.0, 0.999, 10000, m);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            F[3 * i + j] = Fcv.empty() ? 0.0 : Fcv.at<double>(j, i);
    for (size_t i = 0; i < n; i++)
        mask[i] = m.empty() ? 0 : m.at<unsigned char>((int)i);
    auto once = [&]() {
        cv::Mat G = cv::findFundamentalMat(a, b, cv::USAC_MAGSAC, 1.0, 0.999, 10000);
        (void)G;
    };
    std::vector<double> t(11);
    for (double &v : t) {
        auto t0 = std::chrono::steady_clock::now();
        once();
        v = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    }
    std::sort(t.begin(), t.end());
    return t[5];
}

// One call of findFundamentalMat(USAC_MAGSAC, 1 px, 0.999, max_iters): its F (transposed
// as above) and inlier mask (the high-outlier scenes of bench_robust.c, where one call takes
// up to a second: timed once by the caller, in the same run as porient's).
extern "C" void bench_peer_magsac_iters(size_t n, const double *x1, const double *x2,
                                        int max_iters, double F[9], unsigned char *mask);

extern "C" void bench_peer_magsac_iters(size_t n, const double *x1, const double *x2,
                                        int max_iters, double F[9], unsigned char *mask)
{
    std::vector<cv::Point2d> a(n), b(n);
    for (size_t i = 0; i < n; i++) {
        a[i] = cv::Point2d(x1[3 * i] / x1[3 * i + 2], x1[3 * i + 1] / x1[3 * i + 2]);
        b[i] = cv::Point2d(x2[3 * i] / x2[3 * i + 2], x2[3 * i + 1] / x2[3 * i + 2]);
    }
    cv::Mat m;
    cv::Mat Fcv = cv::findFundamentalMat(a, b, cv::USAC_MAGSAC, 1.0, 0.999, max_iters, m);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            F[3 * i + j] = Fcv.empty() ? 0.0 : Fcv.at<double>(j, i);
    for (size_t i = 0; i < n; i++)
        mask[i] = m.empty() ? 0 : m.at<unsigned char>((int)i);
}
