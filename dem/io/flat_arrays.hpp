#pragma once
// Per-particle values (scalars or fixed-size Eigen vectors) to and from the
// flat row-major arrays HDF5 datasets hold: n values of c components become
// an n x c dataset.

#include <Eigen/Core>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace diefill::dem {

// Components of one value: 1 for a scalar, the size of a fixed-size vector.
template <typename T>
constexpr std::size_t components() {
  if constexpr (std::is_arithmetic_v<T>) {
    return 1;
  } else {
    return static_cast<std::size_t>(T::RowsAtCompileTime);
  }
}

template <typename T>
void append_flat(std::vector<double>& out, const T& value) {
  if constexpr (std::is_arithmetic_v<T>) {
    out.push_back(value);
  } else {
    for (std::size_t c = 0; c < components<T>(); ++c) out.push_back(value[static_cast<Eigen::Index>(c)]);
  }
}

template <typename T>
std::vector<double> flatten(const std::vector<T>& values) {
  std::vector<double> out;
  out.reserve(values.size() * components<T>());
  for (const T& v : values) append_flat(out, v);
  return out;
}

// `what` names the dataset for the error a file of the wrong shape gets.
template <typename T>
std::vector<T> unflatten(const std::vector<double>& flat, const std::string& what) {
  constexpr std::size_t c = components<T>();
  if (flat.size() % c != 0) {
    throw std::runtime_error(what + " holds " + std::to_string(flat.size()) + " numbers, not a multiple of " +
                             std::to_string(c) + " components: the file was written for another dimension.");
  }
  std::vector<T> out(flat.size() / c);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if constexpr (std::is_arithmetic_v<T>) {
      out[i] = flat[i];
    } else {
      for (std::size_t k = 0; k < c; ++k) out[i][static_cast<Eigen::Index>(k)] = flat[c * i + k];
    }
  }
  return out;
}

}  // namespace diefill::dem
