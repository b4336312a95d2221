#include "control/fuzzy/sorted_order.hpp"

namespace octosim::control {

void SortedOrder::update(const RuleVector& key, std::size_t size) {
  if (size != size_) {
    for (std::size_t i = 0; i < size; ++i) perm_[i] = static_cast<std::uint8_t>(i);
    size_ = size;
  }
  for (std::size_t i = 1; i < size_; ++i) {
    const std::uint8_t moving = perm_[i];
    const double k = key[moving];
    std::size_t j = i;
    // Strict > keeps equal keys in place (stability); NaN compares false and stays put.
    while (j > 0 && key[perm_[j - 1]] > k) {
      perm_[j] = perm_[j - 1];
      --j;
    }
    perm_[j] = moving;
  }
}

}  // namespace octosim::control
