// std::seed_seq's generate() over a fixed number of input words, computed as the standard specifies
// ([rand.util.seedseq]) with running indices instead of the five `% n` per output word that libstdc++ computes:
// the same words. Seeding the std::mt19937_64 of a generated case (bench/generate.cc, 624 words) so takes about
// 45,000 instructions instead of 68,000 (callgrind), out of about 135,000 for the whole random_displacement case.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>

namespace vsplan {

template <std::size_t S>
class FixedSeedSeq {
 public:
  using result_type = std::uint32_t;
  explicit FixedSeedSeq(const std::array<std::uint32_t, S>& v) : v_(v) {}

  template <typename It>
  void generate(It begin, It end) const {
    using T = typename std::iterator_traits<It>::value_type;
    const std::size_t n = static_cast<std::size_t>(end - begin);
    if (n == 0) return;
    std::fill(begin, end, T(0x8b8b8b8bu));
    const std::size_t t = n >= 623 ? 11 : n >= 68 ? 7 : n >= 39 ? 5 : n >= 7 ? 3 : (n - 1) / 2;
    const std::size_t p = (n - t) / 2, q = p + t, m = std::max(S + 1, n);
    // k % n, (k + p) % n, (k + q) % n and (k - 1) % n, advanced with k.
    std::size_t kn = 0, kpn = p % n, kqn = q % n, km1 = n - 1;
    const auto advance = [n](std::size_t* i) { *i = *i + 1 == n ? 0 : *i + 1; };
    const auto at = [&begin](std::size_t i) { return static_cast<std::uint32_t>(begin[static_cast<std::ptrdiff_t>(i)]); };
    const auto set = [&begin](std::size_t i, std::uint32_t v) { begin[static_cast<std::ptrdiff_t>(i)] = T(v); };
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t arg = at(kn) ^ at(kpn) ^ at(km1);
      const std::uint32_t r1 = 1664525u * (arg ^ (arg >> 27));
      const std::uint32_t r2 = r1 + (k == 0   ? static_cast<std::uint32_t>(S)
                                     : k <= S ? static_cast<std::uint32_t>(kn) + v_[k - 1]
                                              : static_cast<std::uint32_t>(kn));
      set(kpn, at(kpn) + r1);
      set(kqn, at(kqn) + r2);
      set(kn, r2);
      advance(&kn), advance(&kpn), advance(&kqn), advance(&km1);
    }
    for (std::size_t k = m; k < m + n; ++k) {
      const std::uint32_t arg = at(kn) + at(kpn) + at(km1);
      const std::uint32_t r3 = 1566083941u * (arg ^ (arg >> 27));
      const std::uint32_t r4 = r3 - static_cast<std::uint32_t>(kn);
      set(kpn, at(kpn) ^ r3);
      set(kqn, at(kqn) ^ r4);
      set(kn, r4);
      advance(&kn), advance(&kpn), advance(&kqn), advance(&km1);
    }
  }

 private:
  std::array<std::uint32_t, S> v_;
};

}  // namespace vsplan
