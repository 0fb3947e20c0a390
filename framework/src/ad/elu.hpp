#pragma once
// The tape's one ELU, elu(v) = v for v > 0 and exp(v) - 1 otherwise (the HO2 paper's
// activation, Table 3), shared by the elu op and the products' fused epilogue so that
// both give the same value for every entry. In single precision it is the chosen
// kernel set's (gemm_kernels.hpp: its own exponential on AVX-512 and AVX2,
// elu_vector.hpp); in double precision and with Eigen's kernels it is Eigen's.
#include "ho2/ad/eigen_core.hpp"

namespace ho2::detail {

// Eigen functor for x.unaryExpr(): every element, in packets or alone, goes through
// the same packet code, so results do not depend on an element's position.
template <class T>
struct EluFunctor {
  T operator()(const T& v) const {
    // A lone element goes through the packet code too (std::exp rounds differently).
    using Packet = typename Eigen::internal::packet_traits<T>::type;
    return Eigen::internal::pfirst(packetOp(Eigen::internal::pset1<Packet>(v)));
  }
  template <class Packet>
  Packet packetOp(const Packet& v) const {
    namespace ei = Eigen::internal;
    const Packet zero = ei::pzero(v);
    return ei::pselect(ei::pcmp_le(v, zero), ei::psub(ei::pexp(ei::pmin(v, zero)), ei::pset1<Packet>(T(1))), v);
  }
};

// y[i] = elu(x[i]) for n contiguous entries (x == y allowed): the chosen kernel set's
// elu in single precision, EluFunctor's otherwise (gemm_dispatch.cpp).
void elu(const float* x, float* y, Eigen::Index n);
void elu(const double* x, double* y, Eigen::Index n);

}  // namespace ho2::detail

template <class T>
struct Eigen::internal::functor_traits<ho2::detail::EluFunctor<T>> {
  enum { Cost = 20 * NumTraits<T>::MulCost, PacketAccess = packet_traits<T>::HasExp };
};
