// The linear model as the Jacobian of the large-signal model (issue 21, item 11; docs/dynamics.md
// §9.9). With the thesis setting the Jacobian is eq. 4.22 / 4.27 itself (large_signal_test); in
// the charged layout it carries what that layout's large-signal model adds about the operating
// point: the laminar leakage of both machines, β at the line's own pressure, the pump's tan/sin
// flow and its η_vp, the four-quadrant torque loss, the shuttle-sensing compensator.
//
// The large-signal model's core states are y = [ω, g_A, g_B, φ_s]. The charge circuit holds the
// low line h (at the operating point: B while the motor's load pressure is positive), the
// reduction the thesis makes (§4.1.4): its check valve passes Q_p,max per bar, so the line is
// fast beside the drive and sits at the charge circuit's equilibrium for the other states,
// ġ_h = 0, δg_h = G·δz with G = −(∂ġ_h/∂z)/(∂ġ_h/∂g_h) on z = [ω, g_f, φ_s] (f the free line).
// (The finite charge circuit lets that equilibrium move with the loop's make-up demand, through
// the charge relief's slope; with the thesis setting line B has no dynamics and G = 0.) The
// Jacobian, by central differences, reduces to J_z = J_zz + J_zh·G with b_z = ∂ż/∂u and
// c_z = ∂ż/∂M, and is mapped to the thesis's states x = [ω_m, p_i, q_p] by x = T·z,
//
//   T = [[1, 0, 0], σ·(e₂ᵀ − Gᵀ), ∂q_p/∂z + ∂q_p/∂g_h·Gᵀ],  σ = +1 (B held), −1 (A held),
//
// p_i the load pressure g_A − g_B and q_p the pump's flow into line A (net of its leakage):
// A = T·J_z·T⁻¹, B = T·b_z, C = T·c_z — a change of coordinates, so poles and transfer functions
// are the reduced Jacobian's.
#pragma once

#include "dynamics/large_signal.hpp"
#include "dynamics/model.hpp"

namespace hstcad::dynamics::large_signal {

/// The linear model at K_p [rad/Pa] (0: uncompensated, the operating point found without the
/// compensator) of the model `p`, `e`. Throws std::invalid_argument when the operating point
/// cannot be found (operating()) or the pump's flow does not follow its servo there (the swivel
/// at its limit, or the compensator de-stroking it to zero), so that q_p is no state.
linear_model linearise(const parameters& p, const effects& e, double K_p);

/// linearise() as a family over K_p, the source named for the outputs.
linear_family jacobian_family(const parameters& p, const effects& e);

}  // namespace hstcad::dynamics::large_signal
