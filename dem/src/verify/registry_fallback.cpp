// Case lists of areas that have not contributed verification cases yet.
// Each list moves to its area's source file when that area lands cases.
#include "fiberdem/verify.hpp"

namespace fiberdem::verify {
}  // namespace fiberdem::verify
