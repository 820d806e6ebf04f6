// Matrix types of the network: row-major Eigen matrices for activations (rows = tokens) and maps over
// the one contiguous parameter buffer.
#pragma once
#include <Eigen/Dense>

namespace fastsim::nn {

template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T>
using RowVec = Eigen::Matrix<T, 1, Eigen::Dynamic>;
template <class T>
using ColVec = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <class T>
using MatMap = Eigen::Map<Mat<T>>;
template <class T>
using CMatMap = Eigen::Map<const Mat<T>>;
template <class T>
using RowMap = Eigen::Map<RowVec<T>>;
template <class T>
using CRowMap = Eigen::Map<const RowVec<T>>;

}  // namespace fastsim::nn
