// Timing shared by the C++ peers of the benchmark (tools/bench/*.cpp), the scheme of
// bench_run in bench.c, so that the same-run ratios compare like with like.
#ifndef PORIENT_BENCH_PEER_HPP
#define PORIENT_BENCH_PEER_HPP

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

// nanoseconds since t0
static inline double elapsed_ns(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0)
        .count();
}

// The median time of one call of once(), in ns: the calls are batched (the batch doubled,
// up to max_inner calls) until a batch takes about 2 ms, then 31 batches are timed.
template <class F> static double median_ns(F once, size_t max_inner = size_t(1) << 20)
{
    size_t inner = 1;
    for (;;) {
        auto t0 = std::chrono::steady_clock::now();
        for (size_t i = 0; i < inner; i++)
            once();
        double ns = elapsed_ns(t0);
        if (ns > 2e6 || inner > max_inner)
            break;
        inner *= 2;
    }
    std::vector<double> t(31);
    for (double &v : t) {
        auto t0 = std::chrono::steady_clock::now();
        for (size_t i = 0; i < inner; i++)
            once();
        v = elapsed_ns(t0) / double(inner);
    }
    std::sort(t.begin(), t.end());
    return t[15];
}

#endif
