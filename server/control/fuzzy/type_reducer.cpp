#include "control/fuzzy/type_reducer.hpp"

#include <stdexcept>

#include "control/fuzzy/fixed_point_reducer.hpp"
#include "control/fuzzy/karnik_mendel_reducer.hpp"
#include "control/fuzzy/scan_reducer.hpp"

namespace octosim::control {

std::unique_ptr<TypeReducer> make_type_reducer(TypeReduction method) {
  switch (method) {
    case TypeReduction::fast:
      return std::make_unique<FixedPointReducer>();
    case TypeReduction::km:
      return std::make_unique<KarnikMendelReducer>();
  }
  throw std::invalid_argument("make_type_reducer: unknown method");
}

}  // namespace octosim::control
