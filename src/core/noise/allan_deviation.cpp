#include "noise/allan_deviation.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define FOREARM_ALLAN_X86 1
#endif

namespace forearm {

void cumsum_append(CumulativeSum& c, const double* data, int64_t n, int64_t stride) {
  if (n <= 0) return;
  if (!c.has_offset) {
    c.offset = data[0];
    c.has_offset = true;
  }
  const size_t base = c.s.size();
  c.s.resize(base + n);
  double* out = c.s.data() + base;
  double sum = c.s[base - 1];
  double comp = c.compensation;
  const double offset = c.offset;
  for (int64_t k = 0; k < n; ++k) {
    const double v = (data[k * stride] - offset) - comp;
    const double t = sum + v;
    comp = (t - sum) - v;
    sum = t;
    out[k] = t;
  }
  c.compensation = comp;
}

namespace {

// Σ_{i=i0}^{i1−1} (s[i+2m] − 2 s[i+m] + s[i])², portable, four independent accumulators.
double second_difference_ssd_scalar(const double* s, int64_t m, int64_t i0, int64_t i1) {
  const double* a = s + i0;
  const double* b = a + m;
  const double* c = b + m;
  const int64_t n = i1 - i0;
  double acc[4] = {0, 0, 0, 0};
  int64_t k = 0;
  for (; k + 4 <= n; k += 4) {
    for (int j = 0; j < 4; ++j) {
      const double d = c[k + j] - 2.0 * b[k + j] + a[k + j];
      acc[j] += d * d;
    }
  }
  for (; k < n; ++k) {
    const double d = c[k] - 2.0 * b[k] + a[k];
    acc[0] += d * d;
  }
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

#ifdef FOREARM_ALLAN_X86
__attribute__((target("avx2,fma"))) double second_difference_ssd_avx2(const double* s, int64_t m,
                                                                      int64_t i0, int64_t i1) {
  const double* a = s + i0;
  const double* b = a + m;
  const double* c = b + m;
  const int64_t n = i1 - i0;
  const __m256d two = _mm256_set1_pd(2.0);
  __m256d acc0 = _mm256_setzero_pd(), acc1 = _mm256_setzero_pd();
  __m256d acc2 = _mm256_setzero_pd(), acc3 = _mm256_setzero_pd();
  int64_t k = 0;
  for (; k + 16 <= n; k += 16) {
    __m256d d0 = _mm256_fnmadd_pd(two, _mm256_loadu_pd(b + k),
                                  _mm256_add_pd(_mm256_loadu_pd(a + k), _mm256_loadu_pd(c + k)));
    __m256d d1 =
        _mm256_fnmadd_pd(two, _mm256_loadu_pd(b + k + 4),
                         _mm256_add_pd(_mm256_loadu_pd(a + k + 4), _mm256_loadu_pd(c + k + 4)));
    __m256d d2 =
        _mm256_fnmadd_pd(two, _mm256_loadu_pd(b + k + 8),
                         _mm256_add_pd(_mm256_loadu_pd(a + k + 8), _mm256_loadu_pd(c + k + 8)));
    __m256d d3 =
        _mm256_fnmadd_pd(two, _mm256_loadu_pd(b + k + 12),
                         _mm256_add_pd(_mm256_loadu_pd(a + k + 12), _mm256_loadu_pd(c + k + 12)));
    acc0 = _mm256_fmadd_pd(d0, d0, acc0);
    acc1 = _mm256_fmadd_pd(d1, d1, acc1);
    acc2 = _mm256_fmadd_pd(d2, d2, acc2);
    acc3 = _mm256_fmadd_pd(d3, d3, acc3);
  }
  for (; k + 4 <= n; k += 4) {
    __m256d d0 = _mm256_fnmadd_pd(two, _mm256_loadu_pd(b + k),
                                  _mm256_add_pd(_mm256_loadu_pd(a + k), _mm256_loadu_pd(c + k)));
    acc0 = _mm256_fmadd_pd(d0, d0, acc0);
  }
  const __m256d acc = _mm256_add_pd(_mm256_add_pd(acc0, acc1), _mm256_add_pd(acc2, acc3));
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, acc);
  double total = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
  for (; k < n; ++k) {
    const double d = c[k] - 2.0 * b[k] + a[k];
    total += d * d;
  }
  return total;
}
#endif

using Kernel = double (*)(const double*, int64_t, int64_t, int64_t);

Kernel pick_kernel(bool allow_simd) {
#ifdef FOREARM_ALLAN_X86
  if (allow_simd && allan_simd_available()) return &second_difference_ssd_avx2;
#endif
  return &second_difference_ssd_scalar;
}

void check_grid(int64_t n, const std::vector<int64_t>& m) {
  for (size_t t = 0; t < m.size(); ++t) {
    if (m[t] < 1 || m[t] > n / 2) {
      throw std::invalid_argument("Allan variance: averaging factor " + std::to_string(m[t]) +
                                  " out of range 1.." + std::to_string(n / 2) + " for " +
                                  std::to_string(n) + " samples");
    }
    if (t > 0 && m[t] <= m[t - 1])
      throw std::invalid_argument("Allan variance: m must be ascending and unique");
  }
}

AllanPoint finish(int64_t n, double rate_hz, int64_t m, double ssd, AllanMode mode) {
  AllanPoint p;
  p.m = m;
  p.tau_s = m / rate_hz;
  p.n_clusters = n / m;
  p.n_terms = mode == AllanMode::kOverlapping ? n - 2 * m + 1 : p.n_clusters - 1;
  p.avar = ssd / (2.0 * double(m) * double(m) * double(p.n_terms));
  return p;
}

double non_overlapping_ssd(const double* s, int64_t n, int64_t m) {
  const int64_t terms = n / m - 1;
  double acc[2] = {0, 0};
  for (int64_t k = 0; k < terms; ++k) {
    const int64_t i = k * m;
    const double d = s[i + 2 * m] - 2.0 * s[i + m] + s[i];
    acc[k & 1] += d * d;
  }
  return acc[0] + acc[1];
}

}  // namespace

bool allan_simd_available() {
#ifdef FOREARM_ALLAN_X86
  static const bool ok = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return ok;
#else
  return false;
#endif
}

std::vector<std::vector<AllanPoint>> allan_variance_axes(
    const std::vector<const std::vector<double>*>& axes, double rate_hz,
    const std::vector<int64_t>& m, const AllanSettings& settings) {
  if (!(rate_hz > 0)) throw std::invalid_argument("Allan variance: rate must be positive");
  const size_t n_axes = axes.size();
  const size_t n_tau = m.size();
  std::vector<int64_t> n(n_axes);
  for (size_t a = 0; a < n_axes; ++a) {
    n[a] = static_cast<int64_t>(axes[a]->size()) - 1;
    check_grid(n[a], m);
  }
  std::vector<std::vector<double>> ssd(n_axes, std::vector<double>(n_tau, 0.0));

  if (settings.mode == AllanMode::kNonOverlapping) {
    for (size_t a = 0; a < n_axes; ++a) {
      for (size_t t = 0; t < n_tau; ++t)
        ssd[a][t] = non_overlapping_ssd(axes[a]->data(), n[a], m[t]);
    }
  } else if (n_tau > 0) {
    // Work items: (axis, block of i). Each thread takes a contiguous run of items and keeps its
    // own sums; they are added in a fixed order at the end, so results do not depend on timing.
    const int64_t block = std::max<int64_t>(64, settings.block);
    std::vector<int64_t> first_item(n_axes + 1, 0);
    for (size_t a = 0; a < n_axes; ++a) {
      const int64_t i_count = n[a] - 2 * m.front() + 1;  // the longest sum, at the smallest m
      first_item[a + 1] = first_item[a] + (i_count + block - 1) / block;
    }
    const int64_t items = first_item[n_axes];
    int threads = settings.threads > 0 ? settings.threads
                                       : static_cast<int>(std::thread::hardware_concurrency());
    threads = static_cast<int>(std::clamp<int64_t>(threads, 1, std::max<int64_t>(1, items)));
    const Kernel kernel = pick_kernel(settings.allow_simd);
    std::vector<std::vector<std::vector<double>>> partial(
        threads, std::vector<std::vector<double>>(n_axes, std::vector<double>(n_tau, 0.0)));
    auto work = [&](int th) {
      const int64_t begin = items * th / threads, end = items * (th + 1) / threads;
      size_t a = 0;
      for (int64_t item = begin; item < end; ++item) {
        while (item >= first_item[a + 1]) ++a;
        const int64_t i0 = (item - first_item[a]) * block;
        const double* s = axes[a]->data();
        std::vector<double>& out = partial[th][a];
        for (size_t t = 0; t < n_tau; ++t) {
          const int64_t i_count = n[a] - 2 * m[t] + 1;
          if (i0 >= i_count) break;  // m ascending: the later τ have shorter sums still
          out[t] += kernel(s, m[t], i0, std::min(i0 + block, i_count));
        }
      }
    };
    if (threads == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      for (int th = 1; th < threads; ++th) pool.emplace_back(work, th);
      work(0);
      for (auto& t : pool) t.join();
    }
    for (int th = 0; th < threads; ++th) {
      for (size_t a = 0; a < n_axes; ++a) {
        for (size_t t = 0; t < n_tau; ++t) ssd[a][t] += partial[th][a][t];
      }
    }
  }

  std::vector<std::vector<AllanPoint>> result(n_axes);
  for (size_t a = 0; a < n_axes; ++a) {
    result[a].reserve(n_tau);
    for (size_t t = 0; t < n_tau; ++t)
      result[a].push_back(finish(n[a], rate_hz, m[t], ssd[a][t], settings.mode));
  }
  return result;
}

std::vector<AllanPoint> allan_variance(const std::vector<double>& s, double rate_hz,
                                       const std::vector<int64_t>& m,
                                       const AllanSettings& settings) {
  return allan_variance_axes({&s}, rate_hz, m, settings).front();
}

std::vector<AllanPoint> allan_variance_reference(const std::vector<double>& s, double rate_hz,
                                                 const std::vector<int64_t>& m, AllanMode mode) {
  const int64_t n = static_cast<int64_t>(s.size()) - 1;
  check_grid(n, m);
  std::vector<AllanPoint> out;
  for (int64_t mm : m) {
    double ssd = 0.0;
    if (mode == AllanMode::kOverlapping) {
      for (int64_t i = 0; i + 2 * mm <= n; ++i) {
        const double d = s[i + 2 * mm] - 2.0 * s[i + mm] + s[i];
        ssd += d * d;
      }
    } else {
      ssd = non_overlapping_ssd(s.data(), n, mm);
    }
    out.push_back(finish(n, rate_hz, mm, ssd, mode));
  }
  return out;
}

}  // namespace forearm
