// Contact evaluators by hand: Hertz force and energy, damping, the Coulomb cap, the history
// projection, the Stribeck law, and the force loop's Newton's third law and order symmetry.
#include <gtest/gtest.h>

#include <cmath>

#include "simulator/contact/scenes.h"
#include "simulator/kernel/forces.h"

using namespace sim;
using namespace sim::contact;

namespace {

constexpr double kKn = 1.5e6, kKt = 1.5e6, kTau = 1e-3;
std::vector<double> g_sums;  // per-sphere sums of sqrt(delta R), unused here

// Two mobile spheres, no walls, in a large periodic box.
Particles two_spheres(double ri, double rj, const Vec3& xi, const Vec3& xj) {
  Particles p;
  p.n_mobile = 2;
  p.id = {1, 2};
  p.type = {1, 2};
  p.radius = {ri, rj};
  p.mass = {1e-3, 1e-3};
  p.x = {xi, xj};
  p.v = {Vec3::Zero(), Vec3::Zero()};
  p.w = p.v;
  p.f = p.v;
  p.t = p.v;
  p.f_damp = p.v;
  p.f_tang = p.v;
  p.inv_mass = {1e3, 1e3};
  p.inv_inertia = {1 / (0.4e-3 * ri * ri), 1 / (0.4e-3 * rj * rj)};
  return p;
}

CoulombHertz coulomb(double mu0, double tau = kTau) {
  return CoulombHertz{HertzNormal(kKn), ViscousDamping(kKn, tau, false),
                      CundallStrack<CoulombFriction>(kKt, CoulombFriction(mu0))};
}

}  // namespace

TEST(Hertz, TwoSphereForceAndEnergyByHand) {
  const double ri = 0.0045, rj = 0.0055, delta = 2e-5;
  const double r = ri + rj - delta;
  Particles p = two_spheres(ri, rj, Vec3(0.3, 0.3, 0.3 + r), Vec3(0.3, 0.3, 0.3));
  VerletList list(1e-3);
  list.build(p, Box{1.0, 1.0});
  StepTally t;
  compute_forces<true>(coulomb(1.0), p, list, 1e-5, t, nullptr, g_sums);
  const double r_eff = ri * rj / (ri + rj);  // 0.002475 m
  const double f_hand = kKn * std::sqrt(delta * r_eff) * delta;  // K_N sqrt(delta R) delta
  const double e_hand = std::sqrt(r_eff) * kKn * std::pow(delta, 2.5) / 2.5;
  // hand numbers: sqrt(2e-5 * 0.002475) = 2.2249e-4 m, F = 1.5e6 * 2.2249e-4 * 2e-5 = 6.6746e-3 N
  EXPECT_NEAR(f_hand, 6.6746e-3, 1e-7);
  // delta comes back from positions ~0.3 m apart: cancellation leaves ~1e-13 relative
  EXPECT_NEAR(p.f[0].z(), f_hand, 1e-11 * f_hand);  // at rest: no damping, no tangential force
  EXPECT_NEAR(p.f[0].x(), 0.0, 1e-18);
  EXPECT_EQ(p.f[1], -p.f[0]);
  EXPECT_NEAR(t.sum_e_n, e_hand, 1e-11 * e_hand);
  EXPECT_EQ(t.n_contacts, 1);
  // stiffness 1.5 K_N sqrt(delta R) is dF/ddelta
  const HertzNormal hn(kKn);
  Geometry g{};
  g.delta = delta;
  g.sqrt_dr = std::sqrt(delta * r_eff);
  const double h = 1e-9;
  Geometry g2 = g;
  g2.delta = delta + h;
  g2.sqrt_dr = std::sqrt(g2.delta * r_eff);
  EXPECT_NEAR((hn.force(g2) - hn.force(g)) / h, hn.stiffness(g.sqrt_dr), 1e-3 * hn.stiffness(g.sqrt_dr));
}

TEST(Hertz, DampingTermAndLimitDamping) {
  Geometry g{};
  g.delta = 1e-5;
  g.r_eff = 0.0025;
  g.sqrt_dr = std::sqrt(g.delta * g.r_eff);
  g.n = Vec3(0, 0, 1);
  g.ddelta_dt = -0.05;  // opening fast
  Vec3 xi = Vec3::Zero();
  Result r;
  coulomb(1.0).evaluate(g, xi, 1e-5, r);
  const double expect = g.sqrt_dr * kKn * (g.delta + kTau * g.ddelta_dt);
  EXPECT_DOUBLE_EQ(r.f_n, expect);
  EXPECT_LT(r.f_n, 0.0);  // attractive, as LAMMPS without limit_damping
  EXPECT_FALSE(r.clamped);
  EXPECT_GT(r.p_damping, 0.0);
  CoulombHertz limited{HertzNormal(kKn), ViscousDamping(kKn, kTau, true),
                       CundallStrack<CoulombFriction>(kKt, CoulombFriction(1.0))};
  Result rl;
  limited.evaluate(g, xi, 1e-5, rl);
  EXPECT_EQ(rl.f_n, 0.0);
  EXPECT_TRUE(rl.clamped);
  EXPECT_GE(rl.p_damping, 0.0);
}

TEST(CundallStrack, CoulombCapAndHistoryRescale) {
  const double mu0 = 0.3;
  const CoulombHertz law = coulomb(mu0, 0.0);
  Geometry g{};
  g.n = Vec3(0, 0, 1);
  g.delta = 2e-5;
  g.r_eff = 0.0025;
  g.sqrt_dr = std::sqrt(g.delta * g.r_eff);
  g.v_t = Vec3(0.01, 0.002, 0);
  Vec3 xi = Vec3::Zero();
  const double k_t = kKt * g.sqrt_dr;
  bool slid = false;
  for (int s = 0; s < 2000; ++s) {
    Result r;
    law.evaluate(g, xi, 1e-5, r);
    const double cap = mu0 * std::abs(r.f_n);
    EXPECT_LE(r.f_t.norm(), cap * (1 + 1e-14));
    // the spring always reproduces the force it gives
    EXPECT_NEAR((r.f_t + k_t * xi).norm(), 0.0, 1e-15 * cap);
    if (r.sliding) {
      slid = true;
      EXPECT_NEAR(r.f_t.norm(), cap, 1e-14 * cap);
      EXPECT_NEAR(xi.norm(), cap / k_t, 1e-14 * cap / k_t);
      EXPECT_GT(r.e_friction, 0.0);
      // force opposes the slip direction
      EXPECT_LT(r.f_t.dot(g.v_t), 0.0);
    }
  }
  EXPECT_TRUE(slid);
}

TEST(CundallStrack, HistoryIsProjectedOntoTheRotatingTangentPlane) {
  // Two spheres rolling about each other: n turns, v_T = 0. The history must stay in the
  // tangent plane of the current n and only lose its normal component (no rescaling).
  const CoulombHertz law = coulomb(1e6, 0.0);  // no sliding
  Geometry g{};
  g.delta = 2e-5;
  g.r_eff = 0.0025;
  g.sqrt_dr = std::sqrt(g.delta * g.r_eff);
  g.v_t = Vec3::Zero();
  Vec3 xi(0, 1e-6, 0);  // tangent to n = z initially, along y
  double prev = xi.norm();
  for (int s = 1; s <= 100; ++s) {
    const double a = 0.01 * s;  // n rotates in the x-z plane
    g.n = Vec3(std::sin(a), 0, std::cos(a));
    Result r;
    law.evaluate(g, xi, 1e-5, r);
    EXPECT_NEAR(xi.dot(g.n), 0.0, 1e-22);
    EXPECT_LE(xi.norm(), prev * (1 + 1e-15));
    prev = xi.norm();
  }
  // xi along y is perpendicular to every n in the x-z plane: untouched
  EXPECT_DOUBLE_EQ(xi.y(), 1e-6);
  // a history with a component along the rotation loses exactly (xi.n) n
  Vec3 xi2(1e-6, 0, 0);
  g.n = Vec3(std::sin(0.1), 0, std::cos(0.1));
  const Vec3 expect = xi2 - xi2.dot(g.n) * g.n;
  Result r;
  law.evaluate(g, xi2, 1e-5, r);
  EXPECT_NEAR((xi2 - expect).norm(), 0.0, 1e-22);
}

TEST(Stribeck, BelowAtAndAboveVc) {
  const StribeckFriction s1(1.0, 1e-4, 1.0);
  EXPECT_EQ(s1.mu(0.0), 1.0);
  EXPECT_EQ(s1.mu(0.5e-4), 1.0);
  EXPECT_EQ(s1.mu(1e-4), 1.0);
  EXPECT_DOUBLE_EQ(s1.mu(2e-4), 0.5);
  EXPECT_DOUBLE_EQ(s1.mu(1e-2), 0.01);
  const StribeckFriction s2(0.8, 1e-4, 2.0);
  EXPECT_DOUBLE_EQ(s2.mu(2e-4), 0.2);
  const StribeckFriction s3(1.0, 1e-4, 0.25);
  EXPECT_DOUBLE_EQ(s3.mu(1.6e-3), 0.5);  // 16^-0.25
  EXPECT_THROW(StribeckFriction(1.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(StribeckFriction(1.0, 1e-4, -1.0), std::invalid_argument);
  try {
    StribeckFriction(1.0, -2.0, 1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("contact.v_c"), std::string::npos);
  }
}

TEST(ForceLoop, SwapIAndJGivesTheSameForces) {
  const double ri = 0.0045, rj = 0.0055;
  const Vec3 a(0.3, 0.3, 0.3), b(0.3 + 0.006, 0.3 + 0.004, 0.3 + 0.0051);
  Particles p = two_spheres(ri, rj, a, b);
  p.v = {Vec3(0.01, -0.02, 0.003), Vec3(-0.004, 0.001, 0.002)};
  p.w = {Vec3(1.0, 2.0, -3.0), Vec3(-0.5, 0.2, 4.0)};
  Particles q = two_spheres(rj, ri, b, a);
  q.v = {p.v[1], p.v[0]};
  q.w = {p.w[1], p.w[0]};
  VerletList lp(1e-3), lq(1e-3);
  lp.build(p, Box{1, 1});
  lq.build(q, Box{1, 1});
  StepTally t;
  const CoulombHertz law = coulomb(0.5);
  for (int s = 0; s < 50; ++s) {
    compute_forces<true>(law, p, lp, 1e-5, t, nullptr, g_sums);
    compute_forces<true>(law, q, lq, 1e-5, t, nullptr, g_sums);
    ASSERT_EQ(t.n_contacts, 1);
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR((p.f[k] - q.f[1 - k]).norm(), 0.0, 1e-12 * p.f[k].norm());
      EXPECT_NEAR((p.t[k] - q.t[1 - k]).norm(), 0.0, 1e-12 * (p.t[k].norm() + 1e-30));
    }
    EXPECT_EQ(p.f[0] + p.f[1], Vec3::Zero());  // Newton's third law, exactly
  }
}

TEST(ForceLoop, PeriodicImageGivesTheSameContact) {
  const double ri = 0.0045, rj = 0.0055;
  const Box box{0.06, 0.04};
  Particles p = two_spheres(ri, rj, Vec3(0.001, 0.02, 0.05), Vec3(0.001 - 0.0099, 0.02, 0.05));
  Particles q = two_spheres(ri, rj, Vec3(0.001, 0.02, 0.05), Vec3(0.001 - 0.0099 + 3 * box.lx, 0.02 - 2 * box.ly, 0.05));
  VerletList lp(1e-3), lq(1e-3);
  lp.build(p, box);
  lq.build(q, box);
  StepTally tp, tq;
  compute_forces<true>(coulomb(0.5), p, lp, 1e-5, tp, nullptr, g_sums);
  compute_forces<true>(coulomb(0.5), q, lq, 1e-5, tq, nullptr, g_sums);
  ASSERT_EQ(tp.n_contacts, 1);
  ASSERT_EQ(tq.n_contacts, 1);
  EXPECT_NEAR((p.f[0] - q.f[0]).norm(), 0.0, 1e-12 * p.f[0].norm());
  EXPECT_GT(p.f[0].x(), 0.0);  // pushed away from the image on its left
}

static_assert(!FrictionlessHertz::has_history, "a frictionless law keeps no tangential history");
static_assert(CoulombHertz::has_history && StribeckHertz::has_history);
