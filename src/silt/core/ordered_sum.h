#pragma once
// A sum over particles that gives the same bits for any thread count: fixed
// blocks, each summed in order, then the block sums in order. Solvers whose
// stopping test reads a mean use it, so that the iteration counts (and thus
// the state) do not depend on the threads.
#include <algorithm>
#include <cstddef>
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

}  // namespace silt
