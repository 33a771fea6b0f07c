// Every law of the law list (simulator/contact/scenes.h) through the same physics tests: a law
// added to the list is picked up here without a line of test code. The normal force is Hertz by
// hand, whatever the friction; the tangential force never exceeds the law's own mu(v) times the
// normal force, opposes the slip when it slides, and is reproduced by the spring; a frictionless
// law has none; the engine built from the law's model name steps the tiny packing with the
// production kernel to the reference kernel's state.
#include <gtest/gtest.h>

#include <cmath>

#include "formats/checkpoint.h"
#include "simulator/app/run.h"
#include "simulator/contact/scenes.h"
#include "simulator/record/recorder.h"
#include "tests/simulator/run_helpers.h"

using namespace sim;
using namespace sim::contact;

namespace {

template <class List>
struct AsTypes;
template <class... F>
struct AsTypes<LawList<F...>> {
  using type = ::testing::Types<F...>;
};

// The [contact] options of the paper scene with a Stribeck threshold, for any law.
ContactParams params_for(const char* model, double tau = 1e-3) {
  ContactParams cp;
  cp.model = model;
  cp.tau = tau;
  cp.mu0 = 0.4;
  cp.v_c = 2e-3;
  cp.alpha = 1.0;
  return cp;
}

Geometry touching(const Vec3& v_t) {
  Geometry g{};
  g.n = Vec3(0, 0, 1);
  g.delta = 2e-5;
  g.r_eff = 0.0025;
  g.sqrt_dr = std::sqrt(g.delta * g.r_eff);
  g.v_t = v_t;
  return g;
}

template <class Friction>
class EveryLaw : public ::testing::Test {};

}  // namespace

TYPED_TEST_SUITE(EveryLaw, AsTypes<Laws>::type);

TYPED_TEST(EveryLaw, NormalForceIsHertzByHand) {
  const ContactParams cp = params_for(TypeParam::model, 0.0);
  const auto law = Laws::make<TypeParam>(cp);
  const Geometry g = touching(Vec3::Zero());
  Vec3 xi = Vec3::Zero();
  Result r;
  law.evaluate(g, xi, 1e-5, r);
  const double hand = cp.k_n * std::sqrt(g.r_eff * g.delta) * g.delta;  // K_N sqrt(R delta) delta
  EXPECT_NEAR(r.f_n, hand, 1e-15 * hand);
  EXPECT_EQ(r.f_t.norm(), 0.0);  // at rest, fresh history
}

TYPED_TEST(EveryLaw, TangentialForceIsCappedByTheLawsOwnMu) {
  const ContactParams cp = params_for(TypeParam::model, 0.0);
  const auto law = Laws::make<TypeParam>(cp);
  const TypeParam friction = TypeParam::from(cp);
  const double k_t = cp.k_t * touching(Vec3::Zero()).sqrt_dr;
  // slip speeds below, at and far above Vc
  for (const double v : {1e-4, 2e-3, 5e-2}) {
    SCOPED_TRACE(v);
    const Geometry g = touching(Vec3(v, 0.2 * v, 0));
    Vec3 xi = Vec3::Zero();
    bool slid = false;
    for (int s = 0; s < 3000; ++s) {  // slip of 3e-5 to 1.5e-2 m: past the cap's 8e-6 m at every v
      Result r;
      law.evaluate(g, xi, 1e-4, r);
      if (!TypeParam::active) {
        ASSERT_EQ(r.f_t.norm(), 0.0);
        continue;
      }
      const double cap = friction.mu(g.v_t.norm()) * std::abs(r.f_n);
      ASSERT_LE(r.f_t.norm(), cap * (1 + 1e-14));
      ASSERT_NEAR((r.f_t + k_t * xi).norm(), 0.0, 1e-15 * cap);  // the spring gives the force
      if (r.sliding) {
        slid = true;
        EXPECT_NEAR(r.f_t.norm(), cap, 1e-14 * cap);
        EXPECT_LT(r.f_t.dot(g.v_t), 0.0);  // against the slip
        EXPECT_GT(r.e_friction, 0.0);
      }
    }
    EXPECT_EQ(slid, TypeParam::active);
  }
}

TYPED_TEST(EveryLaw, EngineByModelNameStepsLikeTheReferenceKernel) {
  // the tiny packing prepared and sheared briefly under this law, as a checkpoint
  const std::string model = TypeParam::model;
  const std::string ckpt = testrun::scratch_in("shearsim_laws_", model + ".ckpt.h5").string();
  Cli cli = testrun::command_line(
      {"shearsim", "--config", testrun::kTinyScene, "--contact.model=" + model, "--protocol.strain_target=0.002",
       "--output.file=" + testrun::scratch_in("shearsim_laws_", model + ".h5").string(), "--output.checkpoint=" + ckpt,
       "--output.sample_every=0", "--output.snapshot_every=0", "--output.progress_seconds=0"});
  run_simulation(cli);
  const formats::CheckpointData ck = formats::read_checkpoint(ckpt);
  const Config& c = cli.config;
  auto run = [&](Engine::Kernel kernel) {
    auto e = engine_from_checkpoint(ck, c.dt, c.skin, c.max_overlap_ratio, c.contact,
                                    [&](Engine& m) { m.kernel = kernel; });
    for (int k = 0; k < 300; ++k) e->step(true, nullptr);
    return e;
  };
  const auto fast = run(Engine::Kernel::fast);
  const auto ref = run(Engine::Kernel::reference);
  EXPECT_GT(fast->tally.n_contacts, 300);
  EXPECT_EQ(fast->tally.n_contacts, ref->tally.n_contacts);
  EXPECT_EQ(fast->tally.n_sliding, ref->tally.n_sliding);
  double scale = 0;
  for (std::size_t i = 0; i < ref->p.n_mobile; ++i) scale = std::max(scale, ref->p.v[i].norm());
  for (std::size_t i = 0; i < ref->p.n_mobile; ++i) {
    ASSERT_LT((fast->p.x[i] - ref->p.x[i]).norm(), 1e-12 * c.d) << i;
    ASSERT_LT((fast->p.v[i] - ref->p.v[i]).norm(), 1e-9 * scale) << i;  // rounding: ~1e-12 measured in test_kernel
  }
}
