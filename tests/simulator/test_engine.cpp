// Two-sphere dynamics through the whole engine: an elastic head-on collision conserves
// energy; a damped one matches a finely integrated solution of the same contact equation.
#include <gtest/gtest.h>

#include <cmath>

#include "simulator/engine/engine.h"
#include "simulator/protocol/scene.h"
#include "tests/simulator/expect_error.h"

using namespace sim;

namespace {

constexpr double kKn = 1.5e6, kM = 1e-3, kR = 0.005;

// Two equal spheres 1e-5 m apart, approaching each other at v0 each along x.
Particles approaching_pair(double v0) {
  Particles p;
  p.n_mobile = 2;
  p.id = {1, 2};
  p.type = {1, 1};
  p.radius = {kR, kR};
  p.mass = {kM, kM};
  p.x = {Vec3(0.2, 0.2, 0.2), Vec3(0.2 + 2 * kR + 1e-5, 0.2, 0.2)};
  finish_particles(p);
  p.v[0] = Vec3(v0, 0, 0);
  p.v[1] = Vec3(-v0, 0, 0);
  return p;
}

std::unique_ptr<Engine> head_on(double v0, double tau, double dt, const std::string& model = "ch",
                                double v_c = 1e-3) {
  Particles p = approaching_pair(v0);
  ContactParams cp;
  cp.model = model;
  cp.k_n = kKn;
  cp.k_t = kKn;
  cp.tau = tau;
  cp.mu0 = 0.5;
  cp.v_c = v_c;
  auto e = make_engine(std::move(p), Box{0.5, 0.5}, Walls{}, dt, 1e-3, 0.25, cp);
  e->setup_forces();
  return e;
}

double kinetic(const Engine& e) {
  double k = 0;
  for (std::size_t i = 0; i < e.p.n_mobile; ++i) k += 0.5 * e.p.mass[i] * e.p.v[i].squaredNorm();
  return k;
}

// Relative motion of the pair: m_eff delta'' = -K_N sqrt(R_eff delta) (delta + tau delta'),
// delta(0) = 0, delta'(0) = v_in; returns the separation speed when delta returns to 0 (RK4).
double reference_exit_speed(double v_in, double tau, double h) {
  const double m_eff = 0.5 * kM, r_eff = 0.5 * kR;
  auto acc = [&](double d, double dd) {
    return d > 0 ? -kKn * std::sqrt(r_eff * d) * (d + tau * dd) / m_eff : 0.0;
  };
  double d = 0, dd = v_in;
  for (int guard = 0; guard < 100000000; ++guard) {
    const double k1d = dd, k1v = acc(d, dd);
    const double k2d = dd + 0.5 * h * k1v, k2v = acc(d + 0.5 * h * k1d, dd + 0.5 * h * k1v);
    const double k3d = dd + 0.5 * h * k2v, k3v = acc(d + 0.5 * h * k2d, dd + 0.5 * h * k2v);
    const double k4d = dd + h * k3v, k4v = acc(d + h * k3d, dd + h * k3v);
    const double nd = d + h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
    const double ndd = dd + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (nd <= 0 && guard > 0) {
      // linear interpolation of the exit speed at delta = 0
      const double f = d / (d - nd);
      return -(dd + f * (ndd - dd));
    }
    d = nd;
    dd = ndd;
  }
  return NAN;
}

}  // namespace

TEST(HeadOn, ElasticCollisionConservesEnergy) {
  auto e = head_on(0.05, 0.0, 1e-6);
  const double k0 = kinetic(*e);
  bool touched = false;
  double worst = 0;
  for (int s = 0; s < 20000; ++s) {
    e->step(true, nullptr);
    touched |= e->tally.n_contacts > 0;
    const double total = kinetic(*e) + e->tally.sum_e_n;
    worst = std::max(worst, std::abs(total - k0) / k0);
  }
  ASSERT_TRUE(touched);
  ASSERT_EQ(e->tally.n_contacts, 0);  // separated again
  EXPECT_LT(std::abs(kinetic(*e) - k0) / k0, 1e-8);  // measured 1.2e-9 at dt = 1e-6 s
  EXPECT_LT(worst, 1e-5);  // during the contact, velocity Verlet's O(dt^2) energy error
  EXPECT_NEAR(e->p.v[0].x(), -0.05, 1e-8);
  EXPECT_EQ(e->p.v[0] + e->p.v[1], Vec3::Zero());  // momentum, exactly
}

TEST(HeadOn, DampedCollisionMatchesTheIntegratedContactEquation) {
  for (double tau : {1e-4, 1e-3}) {
    const double v0 = 0.05;
    auto e = head_on(v0, tau, 1e-7);
    for (int s = 0; s < 100000; ++s) e->step(false, nullptr);
    e->step(true, nullptr);
    ASSERT_EQ(e->tally.n_contacts, 0);
    const double v_out = e->p.v[1].x() - e->p.v[0].x();
    const double ref = reference_exit_speed(2 * v0, tau, 1e-9);
    ASSERT_TRUE(std::isfinite(ref));
    EXPECT_LT(ref, 2 * v0);  // damping does dissipate
    EXPECT_NEAR(v_out / ref, 1.0, 2e-4) << "tau = " << tau << " restitution sim " << v_out / (2 * v0)
                                        << " reference " << ref / (2 * v0);
  }
}

TEST(HeadOn, StribeckWithHugeVcEqualsCoulombBitForBit) {
  // an oblique collision with spin, so that friction acts
  auto ch = head_on(0.05, 1e-3, 1e-6, "ch");
  auto sh = head_on(0.05, 1e-3, 1e-6, "sh", 1e30);
  for (auto* e : {ch.get(), sh.get()}) {
    e->p.w[0] = Vec3(0, 0, 30.0);
    e->p.x[1].y() += 0.002;
    e->setup_forces();
  }
  for (int s = 0; s < 20000; ++s) {
    ch->step(true, nullptr);
    sh->step(true, nullptr);
  }
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(ch->p.x[i], sh->p.x[i]);
    EXPECT_EQ(ch->p.v[i], sh->p.v[i]);
    EXPECT_EQ(ch->p.w[i], sh->p.w[i]);
  }
  EXPECT_GT(ch->p.w[1].norm(), 1.0);  // friction did transfer spin
}

TEST(Engine, RefusesATimeStepPastTheStabilityLimit) {
  expect_error<std::invalid_argument>([] { head_on(0.05, 1e-3, 1e-3); }, {"integration.dt", "stability limit"},
                                      "dt = 1e-3 s must be refused");
}

TEST(Engine, StopsWhenTheOverlapBoundIsPassed) {
  // fast head-on collision of very soft spheres: the overlap grows past the bound
  Particles p = approaching_pair(5.0);
  ContactParams cp;
  cp.model = "ch";
  cp.k_n = 1e4;
  cp.tau = 0;
  auto e = make_engine(std::move(p), Box{0.5, 0.5}, Walls{}, 1e-6, 1e-3, 0.05, cp);
  e->setup_forces();
  expect_error<NumericalError>([&] { for (int s = 0; s < 100000; ++s) e->step(false, nullptr); },
                               {"max_overlap_ratio", "id 1"}, "the overlap bound was never enforced");
}

TEST(HeadOn, ObliqueFrictionalCollisionEnergyBalanceCloses) {
  // kinetic energy lost = damping dissipation + work absorbed by the tangential forces, up to
  // the time-integration error, which must shrink with dt at second order
  for (double tau : {0.0, 1e-3}) {
    double previous = 0;
    for (double dt : {4e-7, 1e-7}) {
      auto e = head_on(0.05, tau, dt, "ch");
      e->p.w[0] = Vec3(0, 0, 30.0);
      e->p.x[1].y() += 0.004;
      e->setup_forces();
      auto kin = [&] {
        double k = 0;
        for (std::size_t i = 0; i < 2; ++i)
          k += 0.5 * e->p.mass[i] * e->p.v[i].squaredNorm() + 0.5 * e->p.w[i].squaredNorm() / e->p.inv_inertia[i];
        return k;
      };
      const double k0 = kin();
      double damp = 0, absorbed = 0, fric = 0;
      bool touched = false;
      for (int s = 0; s < 2000000; ++s) {
        e->step(true, nullptr);
        damp += e->tally.e_damping;
        absorbed += e->tally.e_tangential;
        fric += e->tally.e_friction;
        touched |= e->tally.n_contacts > 0;
        if (touched && e->tally.n_contacts == 0) break;
      }
      ASSERT_TRUE(touched);
      ASSERT_EQ(e->tally.n_contacts, 0);
      EXPECT_GT(fric, 0.0);  // it slid
      const double residual = (k0 - kin() - damp - absorbed) / k0;
      std::printf("tau %g dt %g: kinetic lost %.6e J, damping %.6e J, tangential %.6e J (sliding %.6e J), residual %.3e\n",
                  tau, dt, k0 - kin(), damp, absorbed, fric, residual);
      EXPECT_LT(std::abs(residual), 1e-7);
      if (previous != 0) {
        // second order: a quarter of the step gives at least ten times less (measured 16-53x)
        EXPECT_LT(std::abs(residual), 0.1 * std::abs(previous));
      }
      previous = residual;
    }
  }
}
