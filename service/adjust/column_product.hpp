// Products of the small fixed-size blocks of the error model (24 states and their 9-, 15- and
// 21-state parts) for the filter, the smoother and the error transitions, which run them at every
// step and node.
#pragma once

#include <Eigen/Core>

namespace geotraj::adjust {

// out = a b, column by column as sums of a's columns (out_j = sum_k b_kj a_k): vectorized along
// a's columns and without the packing of a general matrix product, which at these sizes costs
// more than the arithmetic. out must not alias a or b.
template <typename A, typename B, typename Out> void column_product(const A &a, const B &b, Out &&out) {
    for (Eigen::Index j = 0; j < b.cols(); ++j) {
        out.col(j) = a.col(0) * b(0, j);
        for (Eigen::Index k = 1; k < b.rows(); ++k) {
            out.col(j) += a.col(k) * b(k, j);
        }
    }
}

} // namespace geotraj::adjust
