// OpenCV peer of bench_distortion.c: cv::undistortPoints on the same 10⁶ points, with a
// termination criterion given by the caller (OpenCV's default is 5 fixed-point steps and
// no convergence test; its EPS criterion is the reprojection error in pixels). Built only
// when meson finds opencv4. The output of the last run is returned for the accuracy check.
#include <opencv2/calib3d.hpp>

#include "bench_peer.hpp"

extern "C" double bench_peer_undistort_cv(size_t n, const double *xd, const double *K,
                                          const double *dist, int ndist, int maxcount,
                                          double eps, double *out);

extern "C" double bench_peer_undistort_cv(size_t n, const double *xd, const double *K,
                                          const double *dist, int ndist, int maxcount,
                                          double eps, double *out)
{
    cv::Mat src(int(n), 1, CV_64FC2, const_cast<double *>(xd));
    cv::Mat dst(int(n), 1, CV_64FC2, out); // preallocated: OpenCV writes into out
    cv::Mat Km(3, 3, CV_64F, const_cast<double *>(K));
    cv::Mat D(1, ndist, CV_64F, const_cast<double *>(dist));
    if (maxcount <= 0)
        return median_ns([&]() { cv::undistortPoints(src, dst, Km, D, cv::noArray(), Km); }, 1);
    cv::TermCriteria crit(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, maxcount, eps);
    return median_ns(
        [&]() { cv::undistortPoints(src, dst, Km, D, cv::noArray(), Km, crit); }, 1);
}
