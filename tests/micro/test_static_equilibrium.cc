// The static solver of a grain assembly (static_contacts.h, dof_constraints.h,
// static_equilibrium.h) on a small consolidated packing whose wall grains are held: the
// resultants equal Sample's force loop at rest, the Jacobian equals central differences, Newton
// reaches equilibrium at which Sample's own forces balance, the constraint forces of ties and
// mean-value equations have the form their multipliers dictate, the sensitivities equal
// differences of solves, and bad constraints are refused.
#include <algorithm>
#include <cmath>
#include <cosmic/micro/biaxial.h>
#include <cosmic/micro/static_equilibrium.h>
#include <gtest/gtest.h>
#include <random>

using namespace cosmic::micro;

namespace {

/// A 60-grain packing consolidated under walls, copied into a sample without walls; `held`
/// are the grains that touched a wall.
struct Assembly {
  Sample sample;
  std::vector<int> held, free;
  std::vector<int> wall; ///< per grain: the wall it touched, -1 for none
  double d = 0;
};

const Assembly& assembly() {
  static const Assembly a = [] {
    BiaxialParameters p;
    p.grains = 60;
    p.width = 0.04 * std::sqrt(60 / 2500.0);
    p.threads = 1;
    p.consolidation_unbalanced_force = 2e-4;
    const Sample src = relaxed_specimen(p, 1000);
    Assembly out;
    SampleParameters sp = src.parameters();
    sp.walls = false;
    out.sample = Sample(sp);
    for (int g = 0; g < src.size(); ++g) {
      const PolygonView v = src.world_polygon(g);
      out.sample.add_grain(std::vector<Vec2>(v.v, v.v + v.n), src.mass(g) / src.area(g));
    }
    out.wall.assign(src.size(), -1);
    for (std::size_t k = 0; k < src.pairs().size(); ++k)
      if (src.pairs()[k].j < 0 && src.pair_results()[k].area > 0)
        out.wall[src.pairs()[k].i] = -1 - src.pairs()[k].j;
    for (int g = 0; g < src.size(); ++g)
      (out.wall[g] >= 0 ? out.held : out.free).push_back(g);
    out.sample.evaluate_forces();
    out.d = out.sample.mean_equal_area_diameter();
    return out;
  }();
  return a;
}

DofConstraints hold_all(const Assembly& a) {
  DofConstraints c(3 * a.sample.size());
  for (int g : a.held)
    for (int k = 0; k < 3; ++k)
      c.fix(3 * g + k);
  c.close();
  return c;
}

Eigen::VectorXd held_values(const Assembly& a, const Eigen::VectorXd& q, double strain) {
  Eigen::VectorXd b(3 * a.held.size());
  for (std::size_t i = 0; i < a.held.size(); ++i) {
    const int g = a.held[i];
    b(3 * i) = q(3 * g) * (1 + strain);
    b(3 * i + 1) = q(3 * g + 1) * (1 + strain);
    b(3 * i + 2) = q(3 * g + 2);
  }
  return b;
}

} // namespace

TEST(StaticContacts, ResultantsEqualTheForceLoopAtRest) {
  const Assembly& a = assembly();
  Sample s = a.sample;
  s.set_at_rest();
  s.evaluate_forces();
  StaticContacts c(s);
  StaticContactState st;
  c.evaluate(c.configuration(s), false, st);
  ASSERT_GT(st.contacts.size(), 60u);
  double scale = st.mean_contact_force;
  for (int g = 0; g < s.size(); ++g) {
    EXPECT_LT((st.resultant.segment<2>(3 * g) - s.contact_force(g)).norm(), 1e-9 * scale) << g;
    EXPECT_NEAR(st.resultant(3 * g + 2), s.contact_moment(g), 1e-9 * scale * a.d) << g;
  }
  EXPECT_EQ(static_cast<int>(st.contacts.size()), s.diagnostics().grain_contacts);
}

TEST(StaticContacts, JacobianEqualsCentralDifferences) {
  const Assembly& a = assembly();
  StaticContacts c(a.sample);
  const Eigen::VectorXd q = c.configuration(a.sample);
  StaticContactState st, sp, sm;
  c.evaluate(q, true, st);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(c.dofs(), c.dofs());
  for (const StaticContact& ct : st.contacts) {
    const int base[2] = {3 * ct.i, 3 * ct.j};
    for (int r = 0; r < 6; ++r)
      for (int k = 0; k < 6; ++k)
        J(base[r / 3] + r % 3, base[k / 3] + k % 3) += ct.block(r, k);
  }
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  const double h = 1e-7 * a.d;
  for (int t = 0; t < 8; ++t) {
    Eigen::VectorXd v(c.dofs());
    for (int k = 0; k < c.dofs(); ++k)
      v(k) = normal(rng) * (k % 3 == 2 ? 1.0 / a.d : 1.0);
    c.evaluate(q + h * v, false, sp);
    c.evaluate(q - h * v, false, sm);
    ASSERT_EQ(sp.contacts.size(), st.contacts.size());
    ASSERT_EQ(sm.contacts.size(), st.contacts.size());
    const Eigen::VectorXd fd = (sp.resultant - sm.resultant) / (2 * h);
    const Eigen::VectorXd an = J * v;
    EXPECT_LT((fd - an).norm(), 1e-5 * an.norm()) << "direction " << t;
  }
}

TEST(StaticEquilibrium, NewtonReachesTheEquilibriumOfTheForceLoop) {
  const Assembly& a = assembly();
  StaticContacts c(a.sample);
  const DofConstraints k = hold_all(a);
  StaticEquilibrium solver(c, k, a.d);
  Eigen::VectorXd q = c.configuration(a.sample);
  const Eigen::VectorXd b = held_values(a, q, -2e-4); // compress the frame of held grains
  const auto rep = solver.solve(q, b);
  ASSERT_TRUE(rep.converged) << rep.residual_ratio;
  EXPECT_TRUE(rep.stable) << rep.min_pivot_ratio;
  EXPECT_LE(rep.iterations, 8);
  EXPECT_LT(rep.residual_ratio, 1e-9);
  EXPECT_LT(k.violation(q, b), 1e-15);
  Sample s = a.sample;
  for (int g = 0; g < s.size(); ++g)
    s.set_position(g, Vec2(q(3 * g), q(3 * g + 1)), q(3 * g + 2));
  for (int g : a.held)
    s.prescribe_motion(g, Vec2(0, 0), 0);
  s.set_at_rest();
  s.evaluate_forces();
  EXPECT_LT(s.diagnostics().unbalanced_force_ratio, 1e-8);
  // The constraint forces hold the held grains: action = reaction over the whole assembly.
  const Eigen::VectorXd R = solver.constraint_forces();
  Vec2 total(0, 0);
  double mag = 0;
  for (int g : a.held) {
    total += R.segment<2>(3 * g);
    mag += R.segment<2>(3 * g).norm();
    EXPECT_LT((R.segment<2>(3 * g) + s.contact_force(g)).norm(), 1e-9 * mag + 1e-300);
  }
  EXPECT_LT(total.norm(), 1e-9 * mag);
}

TEST(StaticEquilibrium, TiesAndMeanValueEquationsHaveTheirMultipliersForm) {
  const Assembly& a = assembly();
  StaticContacts c(a.sample);
  const int n = c.dofs();
  // Held grains fixed except four: grain p on the left side tied to grain t on the right
  // (x_p - x_t = const, the same for y and theta: a periodic pair), and grains u at the bottom
  // and v at the top joined by 0.3 y_u - 0.7 y_v = const (a weighted distance).
  Eigen::VectorXd q = c.configuration(a.sample);
  // On each wall the grain pressed hardest against it.
  const auto first_on = [&](int wall) {
    int best = -1;
    double f = 0;
    for (int g : a.held)
      if (a.wall[g] == wall && a.sample.contact_force(g).norm() > f) {
        f = a.sample.contact_force(g).norm();
        best = g;
      }
    return best;
  };
  const int p = first_on(Walls::left), t = first_on(Walls::right);
  const int u = first_on(Walls::bottom), v = first_on(Walls::top);
  ASSERT_TRUE(p >= 0 && t >= 0 && u >= 0 && v >= 0);
  DofConstraints k(n);
  std::vector<double> rhs;
  for (int g : a.held)
    if (g != p && g != t && g != u && g != v)
      for (int d = 0; d < 3; ++d) {
        k.fix(3 * g + d);
        rhs.push_back(q(3 * g + d) * (d < 2 ? 1 - 1e-4 : 1.0));
      }
  for (int d = 0; d < 3; ++d) {
    k.add({{3 * p + d, 1.0}, {3 * t + d, -1.0}});
    rhs.push_back(q(3 * p + d) - q(3 * t + d));
  }
  k.add({{3 * u + 1, 0.3}, {3 * v + 1, -0.7}});
  rhs.push_back(0.3 * q(3 * u + 1) - 0.7 * q(3 * v + 1));
  for (int d : {0, 2}) { // the other dofs of u and v held
    k.fix(3 * u + d);
    rhs.push_back(q(3 * u + d));
    k.fix(3 * v + d);
    rhs.push_back(q(3 * v + d));
  }
  k.close();
  const Eigen::VectorXd b = Eigen::Map<Eigen::VectorXd>(rhs.data(), rhs.size());
  StaticEquilibrium solver(c, k, a.d);
  const auto rep = solver.solve(q, b);
  ASSERT_TRUE(rep.converged) << rep.residual_ratio;
  EXPECT_LT(k.violation(q, b), 1e-14);
  const Eigen::VectorXd R = solver.constraint_forces();
  const double f = solver.state().mean_contact_force;
  // A tie transmits equal and opposite forces (its multiplier acts on both with signs +1, -1).
  for (int d = 0; d < 3; ++d)
    EXPECT_NEAR(R(3 * p + d) + R(3 * t + d), 0.0, 1e-8 * f * (d == 2 ? a.d : 1.0)) << d;
  EXPECT_GT(std::abs(R(3 * p)), 1e-3 * f); // and it does transmit something
  // The weighted equation: (R_u, R_v) = lambda (0.3, -0.7) in y.
  EXPECT_NEAR(R(3 * u + 1) / 0.3, -R(3 * v + 1) / 0.7, 1e-8 * f);
  EXPECT_GT(std::abs(R(3 * u + 1)), 1e-3 * f);
  // Every free dof is in equilibrium.
  for (int g : a.free)
    EXPECT_LT(R.segment<2>(3 * g).norm(), 1e-8 * f);
}

TEST(StaticEquilibrium, SensitivitiesEqualDifferencesOfSolves) {
  const Assembly& a = assembly();
  StaticContacts c(a.sample);
  const DofConstraints k = hold_all(a);
  StaticEquilibrium solver(c, k, a.d);
  const Eigen::VectorXd q0 = c.configuration(a.sample);
  const Eigen::VectorXd b = held_values(a, q0, -2e-4);
  Eigen::VectorXd q = q0;
  ASSERT_TRUE(solver.solve(q, b).converged);
  // Direction: a further uniform compression of the held frame.
  const Eigen::VectorXd db = held_values(a, q0, -1.0) - held_values(a, q0, 0.0);
  Eigen::MatrixXd dq, dR;
  solver.sensitivities(db, dq, dR);
  const double h = 1e-7;
  StaticEquilibrium sp(c, k, a.d), sm(c, k, a.d);
  Eigen::VectorXd qp = q, qm = q;
  ASSERT_TRUE(sp.solve(qp, b + h * db).converged);
  ASSERT_TRUE(sm.solve(qm, b - h * db).converged);
  const Eigen::VectorXd fd_q = (qp - qm) / (2 * h);
  const Eigen::VectorXd fd_R = (sp.constraint_forces() - sm.constraint_forces()) / (2 * h);
  EXPECT_LT((fd_q - dq.col(0)).norm(), 1e-4 * dq.col(0).norm());
  EXPECT_LT((fd_R - dR.col(0)).norm(), 1e-4 * dR.col(0).norm());
}

TEST(StaticEquilibrium, DescentFromAFarStartReachesAStableEquilibrium) {
  // The held frame compressed by 0.2 % and by 1 % while the free grains stay where they were:
  // their overlaps with the frame are 5x and 25x those of the consolidated state. The inertial
  // descent, on forces alone, reaches a stable equilibrium, which Newton polishes. At 0.2 % it
  // is the one Newton reaches from the affine predictor; at 1 % Newton from that predictor ends
  // on a saddle of this packing (negative pivot), which the descent, a dynamics, avoids.
  const Assembly& a = assembly();
  StaticContacts c(a.sample);
  const DofConstraints k = hold_all(a);
  const Eigen::VectorXd q0 = c.configuration(a.sample);
  for (const double strain : {-2e-3, -1e-2}) {
    SCOPED_TRACE(strain);
    const Eigen::VectorXd b = held_values(a, q0, strain);
    StaticEquilibrium solver(c, k, a.d);
    Eigen::VectorXd q = q0;
    const int evaluations = solver.descend(q, b, 20000, 1e-6);
    EXPECT_LT(evaluations, 20000);
    EXPECT_LT(k.violation(q, b), 1e-15); // the descent moves the masters only
    const auto lin = solver.linearize(q, b);
    EXPECT_LE(lin.residual_ratio, 1e-6);
    EXPECT_FALSE(lin.converged); // linearize() does not iterate
    EXPECT_TRUE(lin.stable) << lin.min_pivot_ratio;
    const auto rep = solver.solve(q, b); // Newton polishes it
    ASSERT_TRUE(rep.converged && rep.stable) << rep.residual_ratio << " " << rep.min_pivot_ratio;
    EXPECT_LE(rep.iterations, 6);
    if (strain == -2e-3) {
      Eigen::VectorXd q_newton = q0;
      for (int g = 0; g < a.sample.size(); ++g)
        q_newton.segment<2>(3 * g) *= 1 + strain; // the affine predictor
      StaticEquilibrium newton(c, k, a.d);
      const auto ref = newton.solve(q_newton, b);
      ASSERT_TRUE(ref.converged && ref.stable) << ref.residual_ratio << " " << ref.min_pivot_ratio;
      EXPECT_LT((q - q_newton).cwiseAbs().maxCoeff(), 1e-6 * a.d);
    }
    // At the equilibrium, linearize() gives the sensitivities of solve().
    const Eigen::VectorXd db = held_values(a, q0, -1.0) - held_values(a, q0, 0.0);
    Eigen::MatrixXd dq, dR, dq2, dR2;
    solver.sensitivities(db, dq, dR);
    StaticEquilibrium other(c, k, a.d);
    Eigen::VectorXd q2 = q;
    other.linearize(q2, b);
    other.sensitivities(db, dq2, dR2);
    EXPECT_LT((dq - dq2).norm(), 1e-8 * dq.norm());
    EXPECT_LT((dR - dR2).norm(), 1e-8 * dR.norm());
  }
}

/// The test assembly with every grain held, its held frame compressed by `strain`.
struct CompressedFrame {
  explicit CompressedFrame(double strain) : b(held_values(a, q0, strain)) {}
  const Assembly& a = assembly();
  StaticContacts c{a.sample};
  DofConstraints k = hold_all(a);
  Eigen::VectorXd q0 = c.configuration(a.sample);
  Eigen::VectorXd b;
};

TEST(StaticEquilibrium, LeavesASaddleAlongItsUnstableModeAndTheDescentReachesAStableState) {
  // At 1 % Newton from the affine predictor converges to a saddle of this packing. Moved off
  // it by 1e-3 d along its unstable mode, the descent reaches a stable equilibrium. At a stable
  // equilibrium there is no unstable mode: nothing moves.
  const CompressedFrame f(-1e-2);
  Eigen::VectorXd q = f.q0;
  for (int g = 0; g < f.a.sample.size(); ++g)
    q.segment<2>(3 * g) *= 1 - 1e-2; // the affine predictor
  StaticEquilibrium solver(f.c, f.k, f.a.d);
  const auto saddle = solver.solve(q, f.b);
  ASSERT_TRUE(saddle.converged);
  ASSERT_LT(saddle.min_pivot_ratio, -1e-3);
  EXPECT_LT(solver.spectral_stability(), 0.0); // unstable by its eigenvalues too
  const Eigen::VectorXd at_saddle = q;
  const double step = 1e-3 * f.a.d;
  ASSERT_TRUE(solver.leave_saddle(q, f.b, step));
  EXPECT_LT(f.k.violation(q, f.b), 1e-15);
  double moved = 0;
  for (int g = 0; g < f.a.sample.size(); ++g)
    moved = std::max({moved, (q.segment<2>(3 * g) - at_saddle.segment<2>(3 * g)).norm(),
                      std::abs(q(3 * g + 2) - at_saddle(3 * g + 2)) * f.a.d});
  EXPECT_GT(moved, 0.5 * step);
  EXPECT_LE(moved, std::sqrt(2.0) * step * (1 + 1e-12));
  solver.descend(q, f.b, 20000, 1e-6);
  const auto rep = solver.solve(q, f.b);
  ASSERT_TRUE(rep.converged && rep.stable) << rep.residual_ratio << " " << rep.min_pivot_ratio;
  EXPECT_GT(solver.spectral_stability(), 0.0);
  const Eigen::VectorXd stable = q;
  EXPECT_FALSE(solver.leave_saddle(q, f.b, step));
  EXPECT_LT((q - stable).cwiseAbs().maxCoeff(), 1e-12 * f.a.d);
}

TEST(StaticEquilibrium, DescentStopsAgainstTheLargerOfTheMeanAndTheReferenceForce) {
  // With a reference force 100x the mean contact force, the descent stops as soon as the
  // largest free force is within the tolerance of the reference: earlier than without it, and
  // its forces are then above the tolerance relative to the mean, below it relative to the
  // reference. A reference below the mean changes nothing.
  const CompressedFrame f(-1e-2);
  const double tolerance = 1e-6;
  StaticEquilibrium plain(f.c, f.k, f.a.d);
  Eigen::VectorXd q_plain = f.q0;
  const int n_plain = plain.descend(q_plain, f.b, 20000, tolerance);
  const double mean = plain.state().mean_contact_force;
  ASSERT_GT(mean, 0.0);
  StaticEquilibrium low(f.c, f.k, f.a.d);
  Eigen::VectorXd q_low = f.q0;
  EXPECT_EQ(low.descend(q_low, f.b, 20000, tolerance, 0.5 * mean), n_plain);
  EXPECT_EQ((q_low - q_plain).cwiseAbs().maxCoeff(), 0.0);
  StaticEquilibrium high(f.c, f.k, f.a.d);
  Eigen::VectorXd q_high = f.q0;
  const double reference = 100 * mean;
  const int n_high = high.descend(q_high, f.b, 20000, tolerance, reference);
  EXPECT_LT(n_high, n_plain);
  const auto lin = high.linearize(q_high, f.b);
  const double worst = lin.residual_ratio * high.state().mean_contact_force;
  EXPECT_GT(lin.residual_ratio, tolerance);
  EXPECT_LE(worst, tolerance * reference);
}

TEST(DofConstraints, RefusesDependentAndBadEquations) {
  DofConstraints k(6);
  k.add({{0, 1.0}, {1, 1.0}});
  k.add({{1, 1.0}});
  try {
    k.add({{0, 2.0}, {1, 0.0}}); // x0 = x0 + x1 - x1: dependent on the two above
    k.close();
    FAIL() << "accepted a dependent equation";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("equation 2"), std::string::npos) << e.what();
  }
  DofConstraints k2(3);
  EXPECT_THROW(k2.add({{3, 1.0}}), std::invalid_argument);
  EXPECT_THROW(k2.add({{0, 0.0}}), std::invalid_argument);
  k2.fix(2);
  k2.close();
  EXPECT_THROW(k2.fix(1), std::invalid_argument);
  ASSERT_EQ(k2.masters().size(), 2u);
  const Eigen::VectorXd q = k2.expand(Eigen::Vector2d(1, 2), Eigen::VectorXd::Constant(1, 7.0));
  EXPECT_EQ(q, Eigen::Vector3d(1, 2, 7));
}
