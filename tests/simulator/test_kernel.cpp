// The production force kernel (simulator/kernel/fast_forces.h) against the reference kernel
// (simulator/kernel/forces.h) on a sheared tiny packing, for every contact law. Bit identity
// across thread counts and instruction sets, and Stribeck with a huge Vc equal to Coulomb:
// test_kernel_bits.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "simulator/engine/engine.h"
#include "tests/simulator/kernel_helpers.h"

using namespace sim;
using namespace kerneltest;

namespace {

// Largest |a_k - b_k| and largest |a_k| over the spheres (or pairs).
struct VecDiff {
  double diff = 0, scale = 0;
  double rel() const { return scale > 0 ? diff / scale : diff; }
};
VecDiff vec_diff(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  VecDiff d;
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    d.diff = std::max(d.diff, (a[k] - b[k]).norm());
    d.scale = std::max(d.scale, a[k].norm());
  }
  return d;
}
VecDiff flat_diff(const std::vector<double>& a, const std::vector<double>& b) {
  VecDiff d;
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    d.diff = std::max(d.diff, std::abs(a[k] - b[k]));
    d.scale = std::max(d.scale, std::abs(a[k]));
  }
  return d;
}

// Worst relative difference of each compared quantity over a run.
struct Worst {
  std::map<std::string, double> rel;
  void scalar(const std::string& name, double a, double b) {
    const double s = std::max(std::abs(a), std::abs(b));
    const double r = s > 0 ? std::abs(a - b) / s : 0.0;
    rel[name] = std::max(rel[name], r);
  }
  void put(const std::string& name, double r) { rel[name] = std::max(rel[name], r); }
};

// Integer counts of the two kernels: equal. The first few disagreements are printed.
void expect_counts_equal(const StepTally& ref, const StepTally& fast, bool tallied, std::int64_t step,
                         int& reported) {
  auto check = [&](const char* name, std::int64_t a, std::int64_t b) {
    EXPECT_EQ(a, b) << name << " at step " << step;
    if (a != b && reported++ < 5) std::printf("  %s differs at step %lld: reference %lld, fast %lld\n", name,
                                              static_cast<long long>(step), static_cast<long long>(a),
                                              static_cast<long long>(b));
  };
  check("n_clamped", ref.n_clamped, fast.n_clamped);
  check("worst_i", ref.worst_i, fast.worst_i);
  check("worst_j", ref.worst_j, fast.worst_j);
  if (!tallied) return;
  check("n_contacts", ref.n_contacts, fast.n_contacts);
  check("n_wall_contacts", ref.n_wall_contacts, fast.n_wall_contacts);
  check("n_sliding", ref.n_sliding, fast.n_sliding);
}

// The double fields of the two kernels' tallies into w (per-step fields on every step).
void compare_tally(Worst& w, const StepTally& ref, const StepTally& fast, bool tallied, bool stepped) {
  if (stepped) {
    w.scalar("e_damping", ref.e_damping, fast.e_damping);
    w.scalar("e_tangential", ref.e_tangential, fast.e_tangential);
  }
  w.scalar("e_friction", ref.e_friction, fast.e_friction);
  w.scalar("max_sqrt_dr", ref.max_sqrt_dr, fast.max_sqrt_dr);
  w.scalar("max_overlap_ratio", ref.max_overlap_ratio, fast.max_overlap_ratio);
  if (!tallied) return;
  w.scalar("sum_e_n", ref.sum_e_n, fast.sum_e_n);
  w.scalar("sum_e_t", ref.sum_e_t, fast.sum_e_t);
  w.scalar("sum_mu", ref.sum_mu, fast.sum_mu);
}

// Two sinks: the same contacts in the same order, values into w under prefix.
void compare_sinks(Worst& w, const std::string& prefix, const ContactSink& ref, const ContactSink& fast) {
  ASSERT_GT(ref.ci.size(), 0u);
  EXPECT_EQ(ref.ci, fast.ci) << prefix;
  EXPECT_EQ(ref.cj, fast.cj) << prefix;
  EXPECT_EQ(ref.sliding, fast.sliding) << prefix;
  w.put(prefix + ".delta", flat_diff(ref.delta, fast.delta).rel());
  w.put(prefix + ".f_n", flat_diff(ref.f_n, fast.f_n).rel());
  w.put(prefix + ".f_t", flat_diff(ref.f_t, fast.f_t).rel());
  w.put(prefix + ".xi", flat_diff(ref.xi, fast.xi).rel());
  w.put(prefix + ".e_n", flat_diff(ref.e_n, fast.e_n).rel());
}

// Touching pairs, and those whose slip speed |v_T| (from the current velocities) exceeds v_c.
struct Weakening {
  std::int64_t touching = 0, above_vc = 0;
};
Weakening count_weakening(const Engine& e, double v_c) {
  Weakening c;
  const Particles& p = e.p;
  const VerletList& l = e.list;
  for (std::size_t i = 0; i < p.n_mobile; ++i)
    for (std::uint32_t k = l.m_begin[i]; k < l.m_begin[i + 1]; ++k) {
      const std::uint32_t j = l.m_j[k];
      const Vec3 d = p.x[i] - p.x[j] + l.m_shift[k];
      const double rs = p.radius[i] + p.radius[j];
      if (d.squaredNorm() >= rs * rs) continue;
      const Vec3 n = d / d.norm();
      const Vec3 vc = p.v[i] - p.v[j] - (p.radius[i] * p.w[i] + p.radius[j] * p.w[j]).cross(n);
      const Vec3 vt = vc - vc.dot(n) * n;
      ++c.touching;
      c.above_vc += vt.norm() > v_c;
    }
  return c;
}

struct LawCase {
  const char* name;
  std::string model;
  std::string v_c;  // contact.v_c for sh (slipperiness off), else empty
  bool limit_damping;
};

// SH: Vc picked from the scene's slip speeds so that most contacts (measured 29808 of 32165
// over the tallied steps) are in the velocity-weakening branch mu = mu(0) Vc / |v_T| and the
// rest on the plateau: both sides of the select are compared.
const std::vector<LawCase> kCases = {{"ch", "ch", "", false},
                                     {"sh", "sh", "1e-3", false},
                                     {"frictionless", "frictionless", "", false},
                                     {"ch_limit_damping", "ch", "", true}};

// The largest relative difference measured for each quantity (columns: the cases above), over
// all steps: vectors as max_k |a_k - b_k| / max_k |a_k| over spheres or pairs, positions in
// units of d, tally fields as |a - b| / max(|a|, |b|) per step, "sink.*" over the contacts of
// the last step's sink and of collect_contacts on the final state. The tolerance is 100 times
// the measured value; 0 means the kernels agree exactly (friction of a frictionless law, mu of
// Coulomb, torques without friction). SH is the least well conditioned: velocity weakening
// is a negative damping, and the difference grows steadily (no jump) from 1e-17 m/s in v
// after one step, about tenfold every 60-70 steps; with Vc = 1e-4 or 1e-5 m/s it reached
// 1e-9..1e-8 in t and xi by step 300. The energy fields are sums with cancellation (powers
// of both signs; 1 - mu|F_N|/|F_T| of barely sliding contacts in e_friction).
struct Measured {
const char* name;
double value[4];
};
const std::vector<Measured> kMeasured = {
    //                     ch         sh         frictionless ch_limit_damping
    {"setup.f",           {2.586e-16, 2.918e-16, 1.974e-16, 1.751e-16}},
    {"setup.t",           {2.951e-16, 5.903e-16, 0,         2.021e-16}},
    {"x",                 {5.464e-15, 3.624e-14, 3.171e-15, 4.668e-15}},
    {"v",                 {2.557e-12, 1.090e-11, 1.620e-13, 2.520e-12}},
    {"w",                 {2.955e-12, 1.408e-11, 0,         9.165e-13}},
    {"f",                 {2.303e-14, 4.447e-13, 1.150e-13, 2.473e-14}},
    {"t",                 {3.482e-14, 9.418e-12, 0,         2.042e-14}},
    {"xi",                {6.680e-14, 1.344e-11, 0,         4.309e-14}},
    {"e_damping",         {1.709e-12, 6.001e-12, 1.401e-13, 6.845e-13}},
    {"e_tangential",      {6.322e-12, 1.342e-11, 0,         4.206e-10}},
    {"e_friction",        {9.953e-11, 1.624e-10, 0,         4.420e-11}},
    {"max_sqrt_dr",       {4.305e-15, 2.487e-14, 1.081e-14, 1.909e-15}},
    {"max_overlap_ratio", {4.729e-15, 2.892e-14, 2.131e-14, 1.952e-14}},
    {"sum_e_n",           {2.146e-15, 3.074e-15, 2.396e-15, 1.211e-15}},
    {"sum_e_t",           {5.694e-15, 1.829e-13, 0,         3.285e-15}},
    {"sum_mu",            {0,         6.111e-13, 0,         0}},
    {"sink.delta",        {2.345e-14, 4.030e-13, 5.383e-14, 1.942e-14}},
    {"sink.f_n",          {1.794e-14, 3.600e-13, 4.331e-14, 1.690e-14}},
    {"sink.f_t",          {3.591e-14, 8.665e-12, 0,         2.084e-14}},
    {"sink.xi",           {7.200e-14, 1.264e-11, 0,         6.242e-14}},
    {"sink.e_n",          {2.162e-14, 1.722e-13, 5.385e-14, 4.310e-14}},
};

// What the run of one law went through: its laws' branches.
struct Exercised {
  std::int64_t n_sliding = 0, n_contacts = 0, n_clamped = 0;
  double sum_mu = 0;
  Weakening weak;
};

// Both kernels step n_steps from the same state (a tallied step every tally_every); their
// differences go into w, their integer counts must be equal.
void step_both(Engine& ref, Engine& fast, const LawCase& lc, double v_c, Worst& w, Exercised& ex, int& reported) {
  const int n_steps = 300, tally_every = 10;
  ContactSink sink_ref, sink_fast;
  for (int k = 1; k <= n_steps; ++k) {
    const bool tallied = k % tally_every == 0;
    const bool with_sink = k == n_steps;
    ref.step(tallied, with_sink ? &sink_ref : nullptr);
    fast.step(tallied, with_sink ? &sink_fast : nullptr);
    compare_tally(w, ref.tally, fast.tally, tallied, true);
    expect_counts_equal(ref.tally, fast.tally, tallied, k, reported);
    ex.n_clamped += fast.tally.n_clamped;
    if (tallied) {
      ex.n_sliding += fast.tally.n_sliding;
      ex.n_contacts += fast.tally.n_contacts;
      ex.sum_mu += fast.tally.sum_mu;
      if (!lc.v_c.empty()) {
        const Weakening cw = count_weakening(fast, v_c);
        ex.weak.touching += cw.touching;
        ex.weak.above_vc += cw.above_vc;
      }
    }
  }
  // the contacts of the last (tallied) step
  compare_sinks(w, "step_sink", sink_ref, sink_fast);
}

// The final states: spheres, histories, and collect_contacts on them.
void compare_final(Engine& ref, Engine& fast, const LawCase& lc, double d, Worst& w, int& reported) {
  EXPECT_EQ(ref.step_count, fast.step_count);
  EXPECT_EQ(ref.list.n_builds(), fast.list.n_builds());
  w.put("x", vec_diff(ref.p.x, fast.p.x).diff / d);
  w.put("v", vec_diff(ref.p.v, fast.p.v).rel());
  w.put("w", vec_diff(ref.p.w, fast.p.w).rel());
  w.put("f", vec_diff(ref.p.f, fast.p.f).rel());
  w.put("t", vec_diff(ref.p.t, fast.p.t).rel());
  if (lc.model == "frictionless") {
    EXPECT_TRUE(ref.list.m_xi.empty());
    EXPECT_TRUE(fast.list.m_xi.empty());
    w.put("xi", 0.0);
  } else {
    ASSERT_EQ(ref.list.n_pairs(), fast.list.n_pairs());
    EXPECT_EQ(ref.list.m_j, fast.list.m_j);
    w.put("xi", vec_diff(ref.list.m_xi, fast.list.m_xi).rel());
  }
  ContactSink c_ref, c_fast;
  StepTally t_ref, t_fast;
  ref.collect_contacts(c_ref, t_ref);
  fast.collect_contacts(c_fast, t_fast);
  compare_sinks(w, "collect", c_ref, c_fast);
  compare_tally(w, t_ref, t_fast, true, false);
  expect_counts_equal(t_ref, t_fast, true, -1, reported);
}

// The laws' branches were exercised.
void expect_branches(const LawCase& lc, const Exercised& ex) {
  std::printf("%s: %lld contacts, %lld sliding, %lld clamped over the tallied steps; mean mu %.4g", lc.name,
              static_cast<long long>(ex.n_contacts), static_cast<long long>(ex.n_sliding),
              static_cast<long long>(ex.n_clamped), ex.n_contacts ? ex.sum_mu / double(ex.n_contacts) : 0.0);
  if (!lc.v_c.empty())
    std::printf("; %lld of %lld contacts above v_c", static_cast<long long>(ex.weak.above_vc),
                static_cast<long long>(ex.weak.touching));
  std::printf("\n");
  if (lc.model != "frictionless") {
    EXPECT_GT(ex.n_sliding, 0);
  }
  if (!lc.v_c.empty()) {
    EXPECT_GT(ex.weak.above_vc, ex.weak.touching / 2) << "most contacts in the velocity-weakening branch";
    EXPECT_GT(ex.weak.touching - ex.weak.above_vc, 0) << "and some on the plateau";
  }
  if (lc.limit_damping) {
    EXPECT_GT(ex.n_clamped, 0) << "limit_damping never clamped";
  }
}

// Every difference within 100 times its measured value for case c.
void expect_within_tolerance(const Worst& w, std::size_t c) {
  std::size_t checked = 0;
  for (const auto& [name, rel] : w.rel) {
    // both sinks (of the last step and of collect_contacts) share the tolerances "sink.*"
    const bool sink = name.rfind("step_sink.", 0) == 0 || name.rfind("collect.", 0) == 0;
    const std::string key = sink ? "sink" + name.substr(name.find('.')) : name;
    const auto it = std::find_if(kMeasured.begin(), kMeasured.end(), [&](const Measured& m) { return key == m.name; });
    ASSERT_NE(it, kMeasured.end()) << name;
    const double tol = 100 * it->value[c];
    std::printf("  %-22s %.3e (tolerance %.1e)\n", name.c_str(), rel, tol);
    EXPECT_LE(rel, tol) << name;
    ++checked;
  }
  EXPECT_EQ(checked, kMeasured.size() + 5);  // the five sink quantities twice
}

void match_one_law(const fs::path& dir, std::size_t c) {
  const LawCase& lc = kCases[c];
  SCOPED_TRACE(lc.name);
  std::vector<std::string> law = {"contact.model=" + lc.model,
                                  std::string("contact.limit_damping=") + (lc.limit_damping ? "true" : "false")};
  if (!lc.v_c.empty()) {
    law.push_back("contact.slipperiness=0");
    law.push_back("contact.v_c=" + lc.v_c);
  }
  const Prepared s = prepare(dir, law);
  const ContactParams cp = s.config.contact;
  ASSERT_EQ(cp.model, lc.model);
  ASSERT_EQ(cp.limit_damping, lc.limit_damping);
  if (!lc.v_c.empty()) {
    ASSERT_EQ(cp.v_c, std::stod(lc.v_c));
  }
  auto ref = engine_from(s, cp, Engine::Kernel::reference, 1);
  auto fast = engine_from(s, cp, Engine::Kernel::fast, 1);
  Worst w;
  int reported = 0;
  // the set-up evaluation
  ref->setup_forces();
  fast->setup_forces();
  w.put("setup.f", vec_diff(ref->p.f, fast->p.f).rel());
  w.put("setup.t", vec_diff(ref->p.t, fast->p.t).rel());
  compare_tally(w, ref->tally, fast->tally, true, false);
  expect_counts_equal(ref->tally, fast->tally, true, 0, reported);
  ASSERT_GT(ref->tally.n_contacts, 500);
  Exercised ex;
  step_both(*ref, *fast, lc, cp.v_c, w, ex, reported);
  compare_final(*ref, *fast, lc, s.config.d, w, reported);
  expect_branches(lc, ex);
  expect_within_tolerance(w, c);
}

}  // namespace

// The two kernels differ only in rounding: the production kernel multiplies by 1/r where the
// reference divides by r, tests the Coulomb cap on squares, and sums the energy audit's powers
// per block of spheres. For each law, from a tiny packing prepared and sheared with that law,
// both step 300 steps (a tallied step every 10) and must agree to rounding amplified by the
// dynamics. Integer counts (contacts, sliding, clamped, the worst pair) must be equal.
TEST(FastKernel, MatchesTheReferenceKernel) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path dir = scratch_dir("match");
  for (std::size_t c = 0; c < kCases.size(); ++c) match_one_law(dir, c);
  std::printf("MatchesTheReferenceKernel: %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (!HasFailure()) clean_up(dir);
}
