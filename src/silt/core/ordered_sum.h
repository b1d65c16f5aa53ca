#pragma once
// A sum over particles that gives the same bits for any thread count: fixed
// blocks, each summed in order, then the block sums in order. Solvers whose
// stopping test reads a mean use it, so that the iteration counts (and thus
// the state) do not depend on the threads.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace silt {

template <class F>
double orderedSum(std::size_t n, std::vector<double>& partial, F&& term) {
  constexpr std::size_t kBlock = 2048;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  partial.assign(blocks, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    double sum = 0;
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) sum += double(term(i));
    partial[b] = sum;
  }
  double total = 0;
  for (double p : partial) total += p;
  return total;
}

// sum over k in [begin, end) of term(k), in four running sums (slots k, k+1,
// k+2, k+3 of each group of four; the rest into the first), added as
// (s0 + s1) + (s2 + s3). A single running sum waits on its own addition's
// latency at every pair; four let the pairs overlap. The order is fixed by
// the list alone, so the result does not depend on the thread count.
template <typename Value, typename Term>
inline Value fourWaySum(std::uint32_t begin, std::uint32_t end, Value zero, Term&& term) {
  Value s0 = zero, s1 = zero, s2 = zero, s3 = zero;
  std::uint32_t k = begin;
  for (; k + 4 <= end; k += 4) {
    s0 += term(k);
    s1 += term(k + 1);
    s2 += term(k + 2);
    s3 += term(k + 3);
  }
  for (; k < end; ++k) s0 += term(k);
  return (s0 + s1) + (s2 + s3);
}

}  // namespace silt
