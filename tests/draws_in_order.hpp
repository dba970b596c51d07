#pragma once
// Random vectors for tests, drawn element by element. The arguments of a call such as
// Vector3d(u(rng), u(rng), u(rng)) are evaluated in an unspecified order (gcc right to left, clang
// left to right), so the same seed gave other test data in the clang sanitizer build.
#include <Eigen/Core>

namespace imubench::testing {

/// A fixed-size vector whose elements are successive draw() calls, the last element first: gcc's
/// order, the data the tests' tolerances were set with.
template <class Vector, class Draw>
Vector drawnInOrder(Draw&& draw) {
  Vector v;
  for (Eigen::Index i = v.size() - 1; i >= 0; --i) v[i] = draw();
  return v;
}

}  // namespace imubench::testing
