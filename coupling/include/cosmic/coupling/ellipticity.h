#pragma once
/// @file ellipticity.h
/// Loss of ellipticity of a Cosserat material's tangent: the condition for a band (docs/method.md
/// §4.5).
///
/// The balance equations T_ij,j = 0 and m_j,j + ε_3ij T_ij = 0 with T(γ, κ), m(γ, κ),
/// γ_ij = u_i,j + ε_ij3 φ and κ_j = φ,j are second order in u and in φ; φ enters γ without a
/// derivative, so its terms are of lower order, and the principal part is block-diagonal: the
/// acoustic tensor of the displacement, Q_ik(n) = C_ijkl n_j n_l with C_ijkl = ∂T_ij/∂γ_kl, and
/// n_j (∂m_j/∂κ_l) n_l for the rotation. With a positive bending modulus the rotation's part stays
/// positive, and the rate equations admit a band of normal n, a jump of the velocity gradient
/// [u̇_i,j] = g_i n_j with [Ṫ_ij] n_j = 0, exactly where det Q(n) = 0 (Rudnicki & Rice 1975).

#include <Eigen/Dense>

namespace cosmic::coupling {

/// The least ellipticity of a tangent over the band normals n = (cos θ, sin θ).
struct Ellipticity {
  /// min over θ of 2 det Q(n) / |Q(n)|_F², scale-free, in [-1, 1]: 1 for Q = a I, 2 μ (λ + 2 μ) /
  /// (μ² + (λ + 2 μ)²) for isotropic elasticity; 0 where a band of that normal is possible, and
  /// negative past it.
  double indicator = 1;
  double normal_angle = 0; ///< θ of the minimum [rad], in [0, π): the band's normal
};

/// Ellipticity of C = dT/dγ, rows (T11, T12, T21, T22) and columns (γ11, γ12, γ21, γ22), the
/// tangent's order in RevMaterialResponse and docs/method.md §5. The minimum is searched on 360
/// angles and refined by golden section in the bracket of the best one.
Ellipticity ellipticity(const Eigen::Matrix4d& dstress_dstrain);

/// The acoustic tensor Q(n) = C_ijkl n_j n_l of C in that order, for n = (cos θ, sin θ).
Eigen::Matrix2d acoustic_tensor(const Eigen::Matrix4d& dstress_dstrain, double theta);

} // namespace cosmic::coupling
