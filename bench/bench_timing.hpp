#pragma once
// Timing helpers of the side-by-side benchmarks (environment_cost.cpp, obstacle_cost.cpp): medians and extremes of
// the per-round timings, and the median time of one call of a function.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <functional>
#include <vector>

namespace aancf_bench {

inline double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}
inline double smallest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
inline double largest(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

/// The median time of one call of `call` [us]: batches of calls of at least 20 ms, 5 batches.
inline double microseconds_per_call(const std::function<void()>& call) {
    using clock_type = std::chrono::steady_clock;
    int calls = 1;
    for (;;) {  // size a batch
        const auto start = clock_type::now();
        for (int k = 0; k < calls; ++k) call();
        if (std::chrono::duration<double>(clock_type::now() - start).count() >= 0.02) break;
        calls *= 2;
    }
    std::vector<double> batches;
    for (int b = 0; b < 5; ++b) {
        const auto start = clock_type::now();
        for (int k = 0; k < calls; ++k) call();
        batches.push_back(1e6 * std::chrono::duration<double>(clock_type::now() - start).count() / calls);
    }
    return median(batches);
}

}  // namespace aancf_bench
