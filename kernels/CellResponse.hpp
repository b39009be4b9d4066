/// \file CellResponse.hpp
/// \brief Per-specimen sums over the grain pairs that the control of periodic cells needs
///        (POD pass of RegionReduction, region = specimen of the pair's first grain):
///        the Love-Weber stress sum f (x) l and, with the template switch, the affine
///        (Voigt) stiffness and viscosity sums of the contact network
///        (host/dem/CellResponse.hpp; docs/lab-periodic.md "Servo law"). Each contact is
///        summed once, on its first grain's specimen; l = x_second + h n - x_first.
#pragma once

#include "kernels/ContactLaw.hpp"
#include "kernels/ContactLists.hpp"
#include "kernels/GrainState.hpp"
#include "kernels/HomogContact.hpp"
#include "kernels/KokkosCompat.hpp"
#include "kernels/Vec3.hpp"

namespace grainlab {

/// \brief Field layout of one specimen's CellResponsePass sums.
struct CellResponseFields {
  static constexpr int kStress = 0;       ///< 9: sum f_i l_j, row-major [N m]
  static constexpr int kContacts = 9;     ///< contacts summed
  static constexpr int kModulus = 10;     ///< 36: sum T_(ik) l_j l_m, sym index pairs (see sym())
  static constexpr int kViscosity = 46;   ///< 36: sum c_n n_i n_k l_j l_m
  static constexpr int kStressOnly = 10;  ///< fields without the stiffness
  static constexpr int kAll = 82;         ///< fields with the stiffness
  /// \brief Symmetric index of (i, j) in the order xx, yy, zz, yz, xz, xy.
  KOKKOS_INLINE_FUNCTION static int sym(const int i, const int j) {
    return i == j ? i : 6 - i - j;
  }
};

/// \brief Inputs of CellResponsePass (device views of a DemEngine).
template <class MemorySpace>
struct CellResponseInputs {
  using Vec3View = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
  Vec3View position;                                        ///< grain centroids [m]
  Kokkos::View<double*, MemorySpace> mass;                  ///< grain mass [kg]
  typename GrainState<MemorySpace>::FlagView flags;        ///< grain flags (kGrainFixed)
  Kokkos::View<int32_t*, MemorySpace> material;             ///< grain -> material
  Kokkos::View<int32_t*, MemorySpace> specimen;             ///< grain -> specimen (the region)
  PairList<MemorySpace> pairs;
  PairResults<MemorySpace> results;
  Vec3View shift;                                           ///< per pair h n [m] (periodic only)
  int periodic = 0;                                         ///< 1: shift valid
  Kokkos::View<const HookeanCoulomb::Params*, MemorySpace> laws;  ///< material_a * n + material_b
  int n_materials = 0;
};

/// \brief The pass: stress sums, and with WithStiffness the affine response sums
///        E_ijkl V = sum l_j l_m [K_t delta_ik + (K_n - K_t) n_i n_k] and
///        C_ijkl V = sum c_n l_j l_m n_i n_k (K_n, K_t: node stiffness times contacting
///        nodes, K_t = 0 without friction; c_n = 2 zeta sqrt(m_eff K_n), m_eff the reduced mass of the
///        engine's pair damping), stored by the
///        symmetric index pairs (ik), (jm): field 6 sym(i, k) + sym(j, m).
template <class MemorySpace, bool WithStiffness>
struct CellResponsePass : homog::RegionArrayReduction {
  using F = CellResponseFields;
  static constexpr int kFields = WithStiffness ? F::kAll : F::kStressOnly;
  CellResponseInputs<MemorySpace> in;

  KOKKOS_INLINE_FUNCTION int regions_of(const int p, int* rg) const {
    if (in.results.node_count(p) <= 0) return 0;
    rg[0] = in.specimen(in.pairs.first(p));
    return 1;
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int p, double* acc) const { contribute(p, acc, -1); }
  KOKKOS_INLINE_FUNCTION void contribute(const int p, double* acc, const int only) const {
    const int nodes = in.results.node_count(p);
    if (nodes <= 0) return;
    const int a = in.pairs.first(p), b = in.pairs.second(p);
    double* dst = slot(acc, in.specimen(a), only, kFields);
    if (!dst) return;
    double l[3], f[3], n[3];
    for (int d = 0; d < 3; ++d) {
      l[d] = in.position(b, d) - in.position(a, d) + (in.periodic ? in.shift(p, d) : 0.0);
      f[d] = in.results.force(p, d);
      n[d] = in.results.normal(p, d);
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) dst[F::kStress + 3 * i + j] += f[i] * l[j];
    dst[F::kContacts] += 1.0;
    if (!WithStiffness) return;
    const HookeanCoulomb::Params law = in.laws(in.material(a) * in.n_materials + in.material(b));
    const double kn = law.kn * nodes, kt = (law.mu > 0.0 ? law.kt : 0.0) * nodes;
    const double m_eff = effective_mass(in.mass(a), in.flags(a) & kGrainFixed, in.mass(b), in.flags(b) & kGrainFixed);
    const double cn = 2.0 * law.damping_ratio * kmath::sqrt(m_eff * kn);
    constexpr int I[6] = {0, 1, 2, 1, 0, 0}, K[6] = {0, 1, 2, 2, 2, 1};
    for (int u = 0; u < 6; ++u) {
      const int i = I[u], k = K[u];
      const double nn = n[i] * n[k];
      const double t = (i == k ? kt : 0.0) + (kn - kt) * nn, c = cn * nn;
      for (int v = 0; v < 6; ++v) {
        const double ll = l[I[v]] * l[K[v]];
        dst[F::kModulus + 6 * u + v] += t * ll;
        dst[F::kViscosity + 6 * u + v] += c * ll;
      }
    }
  }
};

}  // namespace grainlab
