#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

namespace pptrack {

/// @brief The bits a value up to `largest` needs (at least 1).
inline int BitsFor(std::uint64_t largest) {
  return largest == 0 ? 1 : 64 - __builtin_clzll(largest);
}

/// @brief Sorts `v` by bits [first_bit, first_bit + bits) of its values: a least-significant-
/// digit radix sort in digits of 13 bits, stable (values equal in those bits keep their order),
/// `buffer` its scratch space (kept by the caller from call to call). A digit that all values
/// share costs one counting pass and no move.
inline void RadixSortBits(std::vector<std::uint64_t>* v, std::vector<std::uint64_t>* buffer,
                          int first_bit, int bits) {
  constexpr int kBits = 13;
  constexpr std::size_t kBuckets = std::size_t(1) << kBits;
  buffer->resize(v->size());
  std::vector<std::uint32_t> count(kBuckets);
  for (int done = 0; done < bits; done += kBits) {
    const int shift = first_bit + done;
    std::fill(count.begin(), count.end(), 0u);
    for (const std::uint64_t x : *v) ++count[(x >> shift) & (kBuckets - 1)];
    if (std::find(count.begin(), count.end(), std::uint32_t(v->size())) != count.end()) continue;
    std::uint32_t sum = 0;
    for (std::uint32_t& c : count) {
      const std::uint32_t n = c;
      c = sum;
      sum += n;
    }
    for (const std::uint64_t x : *v) (*buffer)[count[(x >> shift) & (kBuckets - 1)]++] = x;
    v->swap(*buffer);
  }
}

}  // namespace pptrack
