#include "control/fuzzy/sorted_order.hpp"

namespace octosim::control {

void SortedOrder::update(const RuleVector& key, std::size_t size) {
  if (size != size_) {
    for (std::size_t i = 0; i < size; ++i) perm_[i] = static_cast<std::uint16_t>(i);
    size_ = size;
  }
  for (std::size_t i = 0; i < size_; ++i) sorted_[i] = key[perm_[i]];
  // Usually nothing moved since the last step: one branch-free pass says so.
  int out_of_order = 0;
  for (std::size_t i = 1; i < size_; ++i) out_of_order += sorted_[i - 1] > sorted_[i];
  if (out_of_order == 0) return;
  for (std::size_t i = 1; i < size_; ++i) {
    const std::uint16_t moving = perm_[i];
    const double k = sorted_[i];
    std::size_t j = i;
    // Strict > keeps equal keys in place (stability); NaN compares false and stays put.
    while (j > 0 && sorted_[j - 1] > k) {
      perm_[j] = perm_[j - 1];
      sorted_[j] = sorted_[j - 1];
      --j;
    }
    perm_[j] = moving;
    sorted_[j] = k;
  }
}

}  // namespace octosim::control
