#include "cosmic/macro/parameters.h"

#include <filesystem>
#include <stdexcept>

namespace cosmic::macro {

using namespace dealii;

void FiniteElementParameters::declare_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Finite element");
  prm.declare_entry("Displacement degree", "2", Patterns::Integer(1, 4),
                    "Polynomial degree of the Lagrange (FE_Q) displacement element [-].");
  prm.declare_entry("Rotation degree", "1", Patterns::Integer(1, 4),
                    "Polynomial degree of the Lagrange (FE_Q) micro-rotation element [-].");
  prm.leave_subsection();
}

void FiniteElementParameters::parse_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Finite element");
  displacement_degree = prm.get_integer("Displacement degree");
  rotation_degree = prm.get_integer("Rotation degree");
  prm.leave_subsection();
}

void NewtonParameters::declare_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Newton");
  prm.declare_entry("Max iterations", "15", Patterns::Integer(1, 1000),
                    "Newton iterations per load step before the step is cut back [-].");
  prm.declare_entry("Residual tolerance", "1e-8", Patterns::Double(1e-16, 1.0),
                    "Converged if |R_k| <= this * |R_0| (R_0: residual at the start of the "
                    "step, after the new boundary values are imposed) [-] ...");
  prm.declare_entry("Absolute residual", "1e-14", Patterns::Double(0.0, 1e300),
                    "... or |R_k| <= this [N/m] ...");
  prm.declare_entry("Increment tolerance", "1e-6", Patterns::Double(1e-16, 1.0),
                    "... and the last correction |du_k| <= this * |Delta u| of the step [-].");
  prm.declare_entry("Linear step tolerance", "1e-9", Patterns::Double(0.0, 1e-3),
                    "A step with |R_k| <= this * |R_0| is converged whatever the increment "
                    "(the Abaqus 'linear increment' rule), so a linear model converges in one "
                    "iteration [-].");
  prm.declare_entry("Divergence factor", "1e4", Patterns::Double(1.0, 1e300),
                    "The iteration is declared divergent when |R_k| > this * |R_0| [-].");
  prm.declare_entry("Line search steps", "6", Patterns::Integer(0, 30),
                    "Halvings of a Newton correction (after the first iteration of a step) "
                    "while it does not lower |R| or the constitutive model fails at it; the "
                    "smallest one is taken if none does (a failure there fails the step). A "
                    "response with kinks (contacts of an REV that open or close) otherwise "
                    "makes Newton cycle between two iterates. 0: full corrections [-].");
  prm.declare_entry("Line search fallback", "smallest", Patterns::Selection("smallest|full"),
                    "The correction taken when no halving lowers |R|: smallest (the last "
                    "halving) | full (the whole correction: the smallest leaves the iterate "
                    "where it was, and the next iteration asks the same correction again, "
                    "where REVs jump between states from one iterate to the next).");
  prm.declare_entry("Stall residual", "0", Patterns::Double(0.0, 1e300),
                    "A step whose iteration has stalled (|R_k| > |R_(k-2)| / 2, from iteration "
                    "3 on) is accepted if |R_k| <= this, and marked as stalled in the output. A "
                    "response with jumps (an REV that rearranges between two nearby strains) "
                    "has a residual floor of the size of the jump, which no step size removes. "
                    "0: a stalled step is never accepted [N/m].");
  prm.declare_entry("Stall to best iterate", "false", Patterns::Bool(),
                    "With a Stall residual: a step whose iteration stalls above it, or runs out "
                    "of iterations, goes back once to its best iterate (the smallest |R_k|, k >= "
                    "1) if that was within the Stall residual, evaluates the model there again "
                    "and accepts it (stalled) if |R| still is. Where REVs jump between states, "
                    "an iterate within the Stall residual is otherwise left for one past a jump, "
                    "from which the step does not recover.");
  prm.declare_entry("Max correction ratio", "0", Patterns::Double(0.0, 1e300),
                    "A Newton correction after the first of a step (which carries the load "
                    "increment) whose norm exceeds this times the first one's is scaled down to "
                    "it before the line search. Where REVs sit near an instability their "
                    "tangent is nearly singular, and a correction of that size asks strains and "
                    "rotations of order one of them; each REV evaluation there then costs "
                    "seconds. 0: corrections are not limited [-].");
  prm.declare_entry("Progress iterations", "0", Patterns::Integer(0),
                    "A step whose |R| has not fallen below half of |R_0| within this many "
                    "iterations fails at once and is cut back, instead of iterating to Max "
                    "iterations: where REVs flow, an increment too large for them is not "
                    "recovered, and every iteration at it costs the REVs' longest searches. 0: "
                    "off [-].");
  prm.declare_entry("Viscosity", "0", Patterns::Double(0.0, 1e300),
                    "Viscous regularization eta of the load step: the residual adds the stress "
                    "eta (gamma - gamma_n) / dt and the couple stress eta l^2 (kappa - kappa_n) "
                    "/ dt, gamma_n and kappa_n of the last accepted step, dt its increment of "
                    "the pseudo-time t = load factor * final platen strain. Homogeneous "
                    "compression at the platens' rate then adds eta to |T22|; the step's "
                    "tangent gains eta / dt, which makes the step's problem well posed where "
                    "the material softens. The mean viscous stress is reported. 0: none [Pa].");
  prm.declare_entry("Viscous length", "0", Patterns::Double(0.0, 1e300),
                    "Length l of the viscous couple stress eta l^2 dkappa/dt; 0: the curvature "
                    "is not regularized [m].");
  prm.declare_entry("Predictor", "constant", Patterns::Selection("constant|extrapolated"),
                    "The first iterate of a load step: constant (the last accepted solution, "
                    "with the new boundary values spread by the tangent) | extrapolated (the "
                    "last accepted solution plus the last accepted step's increment, scaled "
                    "to this step's; the step's residual at the constant start is still "
                    "|R_0|, and the extrapolation is taken only if the model answers it with a "
                    "smaller |R|). With a viscosity the extrapolated start carries the last "
                    "step's strain rates, so the viscous stress is not lost at the start of "
                    "every step.");
  prm.leave_subsection();
}

void NewtonParameters::parse_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Newton");
  max_iterations = prm.get_integer("Max iterations");
  residual_tolerance = prm.get_double("Residual tolerance");
  absolute_residual = prm.get_double("Absolute residual");
  increment_tolerance = prm.get_double("Increment tolerance");
  linear_tolerance = prm.get_double("Linear step tolerance");
  divergence_factor = prm.get_double("Divergence factor");
  line_search_steps = prm.get_integer("Line search steps");
  line_search_full_fallback = prm.get("Line search fallback") == "full";
  stall_residual = prm.get_double("Stall residual");
  stall_to_best = prm.get_bool("Stall to best iterate");
  max_correction_ratio = prm.get_double("Max correction ratio");
  progress_iterations = prm.get_integer("Progress iterations");
  viscosity = prm.get_double("Viscosity");
  viscous_length = prm.get_double("Viscous length");
  extrapolate = prm.get("Predictor") == "extrapolated";
  prm.leave_subsection();
}

void RegularizationParameters::declare_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Regularization");
  prm.declare_entry("Couple modulus", "0", Patterns::Double(0.0, 1e300),
                    "mu_r of the Cosserat regularization added to the material model's "
                    "response: T += mu_r (gamma - gamma^T), i.e. 2 mu_r (phi - omega) in the "
                    "skew part, omega the continuum rotation. It ties the micro-rotation to the "
                    "continuum rotation where the model does not (an REV's couple modulus is "
                    "near zero). Zero in a homogeneous deformation with phi = omega. 0: none "
                    "[Pa].");
  prm.declare_entry("Bending modulus", "0", Patterns::Double(0.0, 1e300),
                    "B_r of the Cosserat regularization: m += B_r kappa. With a Couple modulus, "
                    "a band's rotation then varies over a length of the order of "
                    "sqrt(B_r / mu_r) and more, instead of across one element. 0: none [N].");
  prm.leave_subsection();
}

void RegularizationParameters::parse_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Regularization");
  couple_modulus = prm.get_double("Couple modulus");
  bending_modulus = prm.get_double("Bending modulus");
  prm.leave_subsection();
}

void LinearSolverParameters::declare_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Linear solver");
  prm.declare_entry("Type", "direct", Patterns::Selection("direct|distributed direct|cg|gmres"),
                    "direct: every rank factorizes the whole tangent with sequential MUMPS "
                    "(PETSc's redundant preconditioner), for small systems, the same in every "
                    "run; distributed direct: MUMPS over the ranks, faster for large systems, "
                    "but its run-time scheduling makes the round-off differ from run to run "
                    "(docs/macro.md); cg or gmres: Krylov solver "
                    "preconditioned by BoomerAMG (hypre), for large ones. cg needs a "
                    "symmetric positive definite tangent.");
  prm.declare_entry("Relative tolerance", "1e-11", Patterns::Double(1e-16, 1e-2),
                    "Krylov solvers stop at |r| <= this * |b| [-].");
  prm.declare_entry("Max iterations", "5000", Patterns::Integer(1, 1000000),
                    "Krylov iterations before the solve is declared failed [-].");
  prm.declare_entry("AMG strong threshold", "0.7", Patterns::Double(0.0, 1.0),
                    "BoomerAMG strength threshold [-]. hypre advises 0.25 for 2D Laplace-like "
                    "problems; for this Q2/Q1 elasticity system 0.7 gave ~2x fewer iterations.");
  prm.declare_entry("AMG aggressive coarsening levels", "1", Patterns::Integer(0, 10),
                    "BoomerAMG levels with aggressive coarsening (lower setup cost and "
                    "memory, more iterations) [-].");
  prm.declare_entry("Symmetric tangent", "true", Patterns::Bool(),
                    "Whether the tangent is symmetric (true for the linear model): MUMPS "
                    "uses LDL^T and BoomerAMG a symmetric smoother.");
  prm.leave_subsection();
}

void LinearSolverParameters::parse_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Linear solver");
  type = prm.get("Type");
  relative_tolerance = prm.get_double("Relative tolerance");
  max_iterations = prm.get_integer("Max iterations");
  amg_strong_threshold = prm.get_double("AMG strong threshold");
  amg_aggressive_levels = prm.get_integer("AMG aggressive coarsening levels");
  symmetric = prm.get_bool("Symmetric tangent");
  prm.leave_subsection();
}

void LoadSteppingParameters::declare_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Load stepping");
  prm.declare_entry("Number of load steps", "10", Patterns::Integer(1, 100000),
                    "Equal load increments from load factor 0 to 1 [-].");
  prm.declare_entry("Max cutbacks", "8", Patterns::Integer(0, 50),
                    "A failed step is halved and retried at most this many times in a row "
                    "before the run stops with an error [-].");
  prm.declare_entry("Small increment", "0.05", Patterns::Double(0, 1),
                    "An accepted step whose load increment is below this fraction of the "
                    "nominal one is small (see Max small steps) [-].");
  prm.declare_entry("Max small steps", "0", Patterns::Integer(0, 100000),
                    "The run stops with an error, naming the step, after this many small steps "
                    "in a row: a load path that stagnates (every step cut back to a sliver of "
                    "the nominal one) would otherwise go on for ever. 0: never [-].");
  prm.leave_subsection();
}

void LoadSteppingParameters::parse_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Load stepping");
  n_steps = prm.get_integer("Number of load steps");
  max_cutbacks = prm.get_integer("Max cutbacks");
  small_increment = prm.get_double("Small increment");
  max_small_steps = prm.get_integer("Max small steps");
  prm.leave_subsection();
}

void OutputParameters::declare_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Output");
  prm.declare_entry("Directory", "output", Patterns::Anything(),
                    "Folder for the CSV and ParaView files (relative to the working directory).");
  prm.declare_entry("Overwrite", "false", Patterns::Bool(),
                    "If false, the run refuses to start when the folder exists and is not "
                    "empty, so earlier results are never overwritten silently.");
  prm.declare_entry("ParaView interval", "1", Patterns::Integer(0, 100000),
                    "Write .pvtu files every this many converged load steps (0: never) [-].");
  prm.leave_subsection();
}

void OutputParameters::parse_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Output");
  directory = prm.get("Directory");
  overwrite = prm.get_bool("Overwrite");
  vtu_interval = prm.get_integer("ParaView interval");
  prm.leave_subsection();
  if (directory.empty())
    throw std::invalid_argument("Output/Directory must not be empty");
}

} // namespace cosmic::macro
