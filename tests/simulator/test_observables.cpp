// The observables of the time series against hand computation on a configuration small
// enough to count: three mobile spheres at rest with chosen overlaps, a patch of three spheres
// in each wall (SPEC sections 2 and 4, formats/SCHEMA.md), and the phi -> Z0 conversion in both
// packing-fraction conventions.
//
// The observables are read from a real HDF5 record, written by the Recorder (the path every
// run takes: Recorder::after_step -> sample_row -> RecordWriter::append_sample) and read back
// with formats::RecordReader, so that the test checks what users read. Every expected value is
// a closed-form expression of the construction's inputs (radii, chosen overlaps and contact
// directions), written out here; nothing expected is computed by the code under test.
//
// Forces are known exactly: every velocity and spin is zero, so ddelta/dt = 0 and the damping
// force K_N tau sqrt(R_ij delta) ddelta/dt vanishes whatever tau is, and the set-up evaluation
// leaves the tangential springs at zero (dt_history = 0), so F_T = 0. Each contact then pushes
// sphere i along n = (r_i - r_j)/|r_i - r_j| with the Hertz force F = K_N sqrt(R_ij delta) delta.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "formats/record.h"
#include "formats/schema.h"
#include "simulator/config/config.h"
#include "simulator/engine/engine.h"
#include "simulator/protocol/protocol.h"
#include "simulator/protocol/scene.h"
#include "simulator/record/recorder.h"
#include "simulator/start/start_file.h"

#include "tests/simulator/run_helpers.h"

using namespace sim;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRel = 1e-12;  // relative tolerance of every floating-point comparison

fs::path scratch(const std::string& name) { return testrun::scratch_in("shearsim_observables_", name); }

// Removes a scratch file, and the scratch folder once it is empty.
void remove_scratch(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
  fs::remove(fs::path(path).parent_path(), ec);  // fails, harmlessly, while other files remain
}

// |a - b| <= kRel |b|, with a message naming the quantity.
void expect_rel(double got, double want, const char* what) {
  EXPECT_NEAR(got, want, kRel * std::abs(want)) << what << ": got " << got << ", hand computation " << want;
}

// ---- The configuration (SI units) -------------------------------------------------------------
//
// d = 1 cm; box X0 x Y0 = 4 d x 3 d, periodic in x and y; bottom wall plane z = 0, top wall
// plane z = Z0. Mobile spheres (mass 1 g each): A small (R = 0.45 d), B and C large (0.55 d);
// wall spheres R = 0.5 d. Indices: A 0, B 1, C 2 | bottom b1 3, b2 4, b3 5 | top t1 6, t2 7, t3 8.
//
// Built as a tree from chosen overlaps delta_1..delta_5, each contact at distance
// L = R_i + R_j - delta along a chosen unit vector:
//   1. A on b1, n (b1 -> A) = (-3/5, 0, 4/5), L1 = R_A + R_w - delta_1:
//      A = (3.8 d, 0.3 d, 4/5 L1), b1 = (3.8 d + 3/5 L1 - X0, 0.3 d, 0): the contact crosses x = X0.
//   2. B on A, straight up: B = A + (0, 0, L2), L2 = R_A + R_B - delta_2.
//   3. t1 on B, n (B -> t1) = (-3/5, 0, 4/5): t1 = B + L3 (-3/5, 0, 4/5), which sets
//      Z0 = 4/5 L1 + L2 + 4/5 L3.
//   4. C beside A through the y boundary: C = A - (0, L4, 0) + (0, Y0, 0), L4 = R_A + R_C - delta_4.
//   5. b2 under C in the plane z = 0, offset along -y: b2 = C - (0, h5, z_A),
//      h5 = sqrt(L5^2 - z_A^2), L5 = R_C + R_w - delta_5, so n (b2 -> C) = (0, h5, z_A) / L5.
// Three wall spheres touch nothing: t2 lies in the top plane 2e-5 m short of touching B (across x = X0,
// inside the Verlet skin, so it is a listed pair), b3 and t3 are far from every mobile sphere.
// Pairs B-C, A-t*, C-t*, B-b* are far apart (checked by the contact list below).
constexpr double kD = 0.01;           // m
constexpr double kX0 = 4 * kD, kY0 = 3 * kD;
constexpr double kRA = 0.45 * kD, kRB = 0.55 * kD, kRC = 0.55 * kD, kRw = 0.5 * kD;
constexpr double kMass = 1e-3;        // kg, every mobile sphere
constexpr double kKn = 1.5e6;         // Pa
constexpr double kDelta1 = 3e-4, kDelta2 = 5e-4, kDelta3 = 4e-4, kDelta4 = 2e-4, kDelta5 = 6e-4;  // m
constexpr double kGap = 2e-5;         // m, B-t2
constexpr double kU = 0.01;           // m/s, relative wall speed, for the shear rate U / Z0

struct Geometry {
  double L1 = kRA + kRw - kDelta1;
  double L2 = kRA + kRB - kDelta2;
  double L3 = kRB + kRw - kDelta3;
  double L4 = kRA + kRC - kDelta4;
  double L5 = kRC + kRw - kDelta5;
  double zA = 0.8 * L1;
  double Z0 = 0.8 * L1 + L2 + 0.8 * L3;
  double h5 = std::sqrt(L5 * L5 - zA * zA);
  double h2 = std::sqrt((kRB + kRw + kGap) * (kRB + kRw + kGap) - (0.8 * L3) * (0.8 * L3));
};

// Effective radius R_ij = (1/R_i + 1/R_j)^-1, Hertz force and energy of one contact.
double r_eff(double ri, double rj) { return 1.0 / (1.0 / ri + 1.0 / rj); }
double hertz_force(double ri, double rj, double delta) { return kKn * std::sqrt(r_eff(ri, rj) * delta) * delta; }
double hertz_energy(double ri, double rj, double delta) {
  return std::sqrt(r_eff(ri, rj)) * kKn * std::pow(delta, 2.5) / 2.5;
}

Particles three_spheres() {
  const Geometry g;
  Particles p;
  p.n_mobile = 3;
  p.n_bottom = 3;
  p.n_top = 3;
  p.id = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  p.type = {kTypeSmall, kTypeLarge, kTypeLarge, kTypeBottomWall, kTypeBottomWall, kTypeBottomWall,
            kTypeTopWall, kTypeTopWall, kTypeTopWall};
  p.radius = {kRA, kRB, kRC, kRw, kRw, kRw, kRw, kRw, kRw};
  p.mass = {kMass, kMass, kMass, 0, 0, 0, 0, 0, 0};
  const Vec3 A(3.8 * kD, 0.3 * kD, g.zA);
  const Vec3 B = A + Vec3(0, 0, g.L2);
  const Vec3 C(3.8 * kD, 0.3 * kD - g.L4 + kY0, g.zA);
  p.x = {A,
         B,
         C,
         Vec3(3.8 * kD + 0.6 * g.L1 - kX0, 0.3 * kD, 0.0),  // b1
         Vec3(3.8 * kD, C.y() - g.h5, 0.0),                 // b2
         Vec3(2.0 * kD, 1.5 * kD, 0.0),                     // b3
         Vec3(3.8 * kD - 0.6 * g.L3, 0.3 * kD, g.Z0),       // t1
         Vec3(3.8 * kD + g.h2 - kX0, 0.3 * kD, g.Z0),       // t2
         Vec3(2.0 * kD, 1.5 * kD, g.Z0)};                   // t3
  finish_particles(p);  // zero velocities and spins
  return p;
}

std::unique_ptr<Engine> engine_at_rest(const std::string& model = "ch") {
  ContactParams cp;
  cp.model = model;
  cp.v_c = 1e-3;  // sh only
  cp.k_n = kKn;
  cp.k_t = kKn;
  cp.tau = 1e-3;  // irrelevant at rest (ddelta/dt = 0), kept at the paper's value
  cp.mu0 = 1.0;
  Walls w;
  w.top_z = Geometry{}.Z0;
  auto e = make_engine(three_spheres(), Box{kX0, kY0}, w, 1e-6, 1e-3, 0.5, cp);
  e->setup_forces();
  return e;
}

// One sample row as the recorder writes it into a record and as a reader gets it back, in
// formats::kObservables order. Also checks that the file holds the recorder's row bit for bit.
std::vector<double> recorded_row(const Engine& e, double shear_rate, const std::string& name) {
  const std::string path = scratch(name + ".h5").string();
  formats::RecordHeader h;
  h.creator_version = "test";
  h.id = e.p.id;
  h.type = e.p.type;
  h.radius = e.p.radius;
  h.n_mobile = static_cast<std::int64_t>(e.p.n_mobile);
  h.box_x = e.box.lx;
  h.box_y = e.box.ly;
  Config c;
  c.d = kD;
  c.sample_every = 1;
  c.snapshot_every = 0;
  std::vector<double> in_memory;
  {
    Recorder rec(c, std::make_unique<formats::RecordWriter>(path, h));
    rec.set_on_sample([&](const Engine&, const double* row) { in_memory.assign(row, row + formats::kObsCount); });
    Audit audit;
    rec.after_step(e, audit, kStageShear, 0.0, shear_rate, nullptr);
    rec.flush();
  }  // the recorder closes its record
  std::vector<double> row;
  {
    formats::RecordReader r(path);
    EXPECT_EQ(r.n_samples(), 1u);
    for (const auto& spec : formats::kObservables) {
      const formats::Series s = r.observable(spec.name);
      EXPECT_EQ(s.value.size(), 1u) << spec.name;
      row.push_back(s.value.empty() ? NAN : s.value[0]);
    }
  }
  EXPECT_EQ(in_memory.size(), row.size());
  for (std::size_t k = 0; k < row.size() && k < in_memory.size(); ++k)
    EXPECT_EQ(row[k], in_memory[k]) << formats::kObservables[k].name;
  remove_scratch(path);
  return row;
}

}  // namespace

// The configuration is the one described above: exactly these five touching pairs, with the
// chosen overlaps and Hertz forces (also a check that the periodic images are found).
TEST(Observables, HandMadeConfigurationHasExactlyTheChosenContacts) {
  auto e = engine_at_rest();
  ContactSink sink;
  StepTally t;
  e->collect_contacts(sink, t);
  const std::vector<std::int64_t> ci = {0, 0, 0, 1, 2}, cj = {1, 2, 3, 6, 4};  // A-B, A-C, A-b1, B-t1, C-b2
  const double delta[] = {kDelta2, kDelta4, kDelta1, kDelta3, kDelta5};
  const double ri[] = {kRA, kRA, kRA, kRB, kRC}, rj[] = {kRB, kRC, kRw, kRw, kRw};
  ASSERT_EQ(sink.ci, ci);
  ASSERT_EQ(sink.cj, cj);
  for (std::size_t k = 0; k < ci.size(); ++k) {
    // delta = R_i + R_j - |r_i - r_j| loses digits to cancellation (|r| ~ 1e-2 m, delta ~ 1e-4 m)
    EXPECT_NEAR(sink.delta[k], delta[k], 1e-11 * delta[k]) << "contact " << k;
    EXPECT_NEAR(sink.f_n[k], hertz_force(ri[k], rj[k], delta[k]), 1e-11 * hertz_force(ri[k], rj[k], delta[k]));
    EXPECT_EQ(sink.f_t[3 * k] * sink.f_t[3 * k] + sink.f_t[3 * k + 1] * sink.f_t[3 * k + 1] +
                  sink.f_t[3 * k + 2] * sink.f_t[3 * k + 2],
              0.0);
  }
}

// n_C: mean over mobile spheres of the number of touching neighbours, wall spheres included
// (SPEC section 4). A touches b1, B, C (3); B touches A, t1 (2; t2 is 2e-5 m short of it);
// C touches A, b2 (2). n_C = (3 + 2 + 2) / 3 = 7/3: a mobile-mobile contact counts for both
// spheres, a wall contact for its mobile sphere only, and wall spheres are not averaged over.
TEST(Observables, ContactNumberIsTheMeanOverMobileSpheresWithWallContacts) {
  auto e = engine_at_rest();
  const auto row = recorded_row(*e, kU / Geometry{}.Z0, "n_c");
  expect_rel(row[formats::kNC], (3.0 + 2.0 + 2.0) / 3.0, "n_C");
  EXPECT_EQ(row[formats::kNContacts], 5.0);  // touching pairs: 2 mobile-mobile + 3 mobile-wall
}

// The same configuration under the other two laws. At rest the normal observables do not
// depend on the friction law, so they equal the CH row, whose values the tests around this one
// check by hand; no contact slides, and the mean mu is mu(0) = mu0 = 1 for SH (Stribeck at zero
// sliding speed) and 0 without friction.
TEST(Observables, StribeckAndFrictionlessRowsAtRestMatchTheHandValues) {
  const double shear_rate = kU / Geometry{}.Z0;
  const auto ch = recorded_row(*engine_at_rest("ch"), shear_rate, "law_ch");
  EXPECT_EQ(ch[formats::kMeanMu], 1.0);
  for (const auto& [model, mu] : {std::pair<std::string, double>{"sh", 1.0}, {"frictionless", 0.0}}) {
    SCOPED_TRACE(model);
    const auto row = recorded_row(*engine_at_rest(model), shear_rate, "law_" + model);
    for (int k : {formats::kNC, formats::kNContacts, formats::kRhoEE, formats::kBottomFx, formats::kBottomFz,
                  formats::kTopFx, formats::kTopFz, formats::kShearStress, formats::kNormalStress})
      EXPECT_EQ(row[k], ch[k]) << formats::kObservables[k].name;
    EXPECT_EQ(row[formats::kFracSliding], 0.0);
    EXPECT_EQ(row[formats::kMeanMu], mu);
    EXPECT_EQ(row[formats::kRhoET], 0.0);
  }
}

// rho_EE = sum over contacts of E_N = sqrt(R_ij) K_N delta^2.5 / 2.5, over X0 Y0 Z0 (Pa),
// Z0 the height of the top wall's centre plane. At rest with no tangential history the
// tangential spring energy and the kinetic energy vanish.
TEST(Observables, ElasticEnergyDensityIsTheHertzEnergyOverTheBoxVolume) {
  const Geometry g;
  auto e = engine_at_rest();
  const auto row = recorded_row(*e, kU / g.Z0, "rho_ee");
  const double e_n = hertz_energy(kRA, kRw, kDelta1)    // A-b1
                     + hertz_energy(kRA, kRB, kDelta2)  // A-B
                     + hertz_energy(kRB, kRw, kDelta3)  // B-t1
                     + hertz_energy(kRA, kRC, kDelta4)  // A-C
                     + hertz_energy(kRC, kRw, kDelta5); // C-b2
  expect_rel(row[formats::kRhoEE], e_n / (kX0 * kY0 * g.Z0), "rho_EE");
  expect_rel(row[formats::kTopWallZ], g.Z0, "top_wall_z");
  EXPECT_EQ(row[formats::kRhoET], 0.0);
  EXPECT_EQ(row[formats::kRhoK], 0.0);
}

// Wall loads. Sign convention (formats/SCHEMA.md, record/recorder.cpp sample_row):
//   bottom_force_*, top_force_*: the force the mobile spheres exert ON that wall (N), i.e. for a
//     contact with n pointing from the wall sphere to the mobile sphere, -F n summed over the
//     wall's spheres;
//   shear_stress  = (bottom_force_x - top_force_x) / (2 X0 Y0): the mean of the two walls'
//     shear tractions, > 0 when the spheres drag the bottom wall along +x and the top wall
//     along -x (what a shear with the top wall moving +x produces);
//   normal_stress = (top_force_z - bottom_force_z) / (2 X0 Y0): the mean of the two walls'
//     normal loads, > 0 in compression.
// Contacts here: b1 gets -F1 (-3/5, 0, 4/5), b2 gets -F5 (0, h5, z_A) / L5, t1 gets
// -F3 (3/5, 0, -4/5) (n from t1 to B). The spheres are not in equilibrium, so the two walls
// carry different loads and the means are not those of one wall.
TEST(Observables, WallForcesAndStressesFollowTheDocumentedSignConvention) {
  const Geometry g;
  auto e = engine_at_rest();
  const auto row = recorded_row(*e, kU / g.Z0, "walls");
  const double f1 = hertz_force(kRA, kRw, kDelta1), f3 = hertz_force(kRB, kRw, kDelta3),
               f5 = hertz_force(kRC, kRw, kDelta5);
  const double area = kX0 * kY0;
  const double fb_x = 0.6 * f1, fb_y = -f5 * g.h5 / g.L5, fb_z = -0.8 * f1 - f5 * g.zA / g.L5;
  const double ft_x = -0.6 * f3, ft_z = 0.8 * f3;
  expect_rel(row[formats::kBottomFx], fb_x, "bottom_force_x");
  expect_rel(row[formats::kBottomFy], fb_y, "bottom_force_y");
  expect_rel(row[formats::kBottomFz], fb_z, "bottom_force_z");
  expect_rel(row[formats::kTopFx], ft_x, "top_force_x");
  EXPECT_NEAR(row[formats::kTopFy], 0.0, kRel * f3) << "top_force_y";
  expect_rel(row[formats::kTopFz], ft_z, "top_force_z");
  // each wall's stresses: normal and shear force over the wall area X0 Y0
  const double p_bottom = 0.8 * f1 + f5 * g.zA / g.L5, p_top = 0.8 * f3;  // N, pushing the walls apart
  const double s_bottom = 0.6 * f1, s_top = 0.6 * f3;                       // N, along +x (bottom), -x (top)
  expect_rel(-row[formats::kBottomFz] / area, p_bottom / area, "bottom wall normal stress");
  expect_rel(row[formats::kTopFz] / area, p_top / area, "top wall normal stress");
  expect_rel(row[formats::kBottomFx] / area, s_bottom / area, "bottom wall shear stress");
  expect_rel(-row[formats::kTopFx] / area, s_top / area, "top wall shear stress");
  // recorded stresses: the means of the two walls
  expect_rel(row[formats::kNormalStress], (p_bottom + p_top) / (2 * area), "normal_stress");
  expect_rel(row[formats::kShearStress], (s_bottom + s_top) / (2 * area), "shear_stress");
  EXPECT_GT(row[formats::kNormalStress], 0.0);
  EXPECT_GT(row[formats::kShearStress], 0.0);
}

// I = gdot d / sqrt(P / rho_s), gdot = U / Z0, d the scene's length unit (wall-sphere
// diameter), P = normal_stress. rho_s, the material density, is defined by the code as the
// total mobile mass over the total mobile volume: with spheres of equal mass m (SPEC section 2)
// the small and large spheres have different densities, m / (4/3 pi R^3), and rho_s is
// 3 m / (4/3 pi (R_A^3 + R_B^3 + R_C^3)) here: neither sphere's own density.
TEST(Observables, InertiaNumberUsesTheNormalStressAndMobileMassOverMobileVolume) {
  const Geometry g;
  auto e = engine_at_rest();
  const double gdot = kU / g.Z0;
  const auto row = recorded_row(*e, gdot, "inertia");
  const double f1 = hertz_force(kRA, kRw, kDelta1), f3 = hertz_force(kRB, kRw, kDelta3),
               f5 = hertz_force(kRC, kRw, kDelta5);
  const double pressure = (0.8 * f1 + f5 * g.zA / g.L5 + 0.8 * f3) / (2 * kX0 * kY0);
  const double rho_s = 3 * kMass / (4.0 / 3.0 * kPi * (kRA * kRA * kRA + kRB * kRB * kRB + kRC * kRC * kRC));
  expect_rel(row[formats::kInertiaNumber], gdot * kD / std::sqrt(pressure / rho_s), "inertia_number");
  // the two sizes' own densities give other numbers, so the definition is really checked
  const double rho_small = kMass / (4.0 / 3.0 * kPi * kRA * kRA * kRA);
  EXPECT_GT(std::abs(row[formats::kInertiaNumber] / (gdot * kD / std::sqrt(pressure / rho_small)) - 1), 0.1);
  // no shear, no inertia number (the compression stage records 0)
  const auto still = recorded_row(*e, 0.0, "inertia_still");
  EXPECT_EQ(still[formats::kInertiaNumber], 0.0);
}

// phi -> Z0 through sim::validate for the paper's scene (576 spheres of 0.9 d, 1091 of 1.1 d,
// X0 = 12 d, Y0 = 8 d, d = 1 cm). paper: phi = (V_mobile + V_wall_in) / (X0 Y0 Z0) with
// V_wall_in = (X0 Y0 / d^2) (pi/6) d^3 (half of every sphere of both walls); mobile:
// phi = V_mobile / (X0 Y0 Z0). SPEC section 2 prints 15.997 d / 15.217 d at 0.671 and
// 17.257 d / 16.415 d at 0.622.
TEST(Observables, PhiGivesZ0InBothConventionsForThePaperScene) {
  const double d = 0.01, x0 = 12 * d, y0 = 8 * d;
  const double v_mobile = kPi / 6 * (576 * std::pow(0.9 * d, 3) + 1091 * std::pow(1.1 * d, 3));
  const double v_wall = (x0 * y0 / (d * d)) * kPi / 6 * d * d * d;
  struct Case {
    double phi;
    const char* convention;
    double printed_z0_over_d;
  };
  for (const Case k : {Case{0.671, "paper", 15.997}, Case{0.671, "mobile", 15.217}, Case{0.622, "paper", 17.257},
                       Case{0.622, "mobile", 16.415}}) {
    SCOPED_TRACE(std::string(k.convention) + " phi = " + std::to_string(k.phi));
    Config c;
    c.contact.model = "ch";
    c.phi = k.phi;
    c.phi_convention = k.convention;
    ASSERT_EQ(c.n_small, 576);
    ASSERT_EQ(c.n_large, 1091);
    ASSERT_EQ(c.d, d);
    ASSERT_EQ(c.box_x, x0);
    ASSERT_EQ(c.box_y, y0);
    validate(c);
    const bool paper = std::string(k.convention) == "paper";
    const double z0 = (paper ? v_mobile + v_wall : v_mobile) / (x0 * y0 * k.phi);
    expect_rel(c.z0, z0, "Z0");
    EXPECT_NEAR(c.z0 / d, k.printed_z0_over_d, 5e-4) << "SPEC's printed digits";
    // both conventions reported, consistent with the Z0 found
    expect_rel(c.phi_paper, (v_mobile + v_wall) / (x0 * y0 * z0), "phi_paper");
    expect_rel(c.phi_mobile, v_mobile / (x0 * y0 * z0), "phi_mobile");
    expect_rel(paper ? c.phi_paper : c.phi_mobile, k.phi, "phi in its own convention");
    expect_rel(c.phi_paper / c.phi_mobile, (v_mobile + v_wall) / v_mobile, "phi_paper / phi_mobile");
    expect_rel(c.shear_rate, c.wall_speed / z0, "shear rate U / Z0");
  }
}

// A box one can count: X0 = 2 d, Y0 = d (two wall spheres per wall), one small and one large
// sphere, phi = pi/20. V_mobile = (pi/6) (0.9^3 + 1.1^3) d^3 = (pi/6) 2.06 d^3, the walls' halves
// (X0 Y0 / d^2) (pi/6) d^3 = (pi/6) 2 d^3, so
//   paper:  Z0 = (pi/6)(2.06 + 2) d^3 / (2 d^2 pi/20) = 4.06 * 20/12 d = 6.7666... d
//   mobile: Z0 = (pi/6) 2.06 d^3 / (2 d^2 pi/20)      = 2.06 * 20/12 d = 3.4333... d
TEST(Observables, PhiGivesZ0InBothConventionsForAHandCountableBox) {
  for (const std::string convention : {"paper", "mobile"}) {
    SCOPED_TRACE(convention);
    Config c;
    c.contact.model = "ch";
    c.n_small = 1;
    c.n_large = 1;
    c.d = 0.01;
    c.box_x = 0.02;
    c.box_y = 0.01;
    c.phi = kPi / 20;
    c.phi_convention = convention;
    c.phi_init = 0.05;  // the placement box must be taller than Z0 (phi_mobile is 0.08 here)
    validate(c);
    const bool paper = convention == "paper";
    expect_rel(c.z0, (paper ? 4.06 : 2.06) * 20.0 / 12.0 * 0.01, "Z0");
    // phi_paper = (pi/6) 4.06 d^3 / (2 d^2 Z0), phi_mobile = (pi/6) 2.06 d^3 / (2 d^2 Z0)
    expect_rel(c.phi_paper, kPi / 6 * 4.06 * 0.01 / (2 * c.z0), "phi_paper");
    expect_rel(c.phi_mobile, kPi / 6 * 2.06 * 0.01 / (2 * c.z0), "phi_mobile");
    expect_rel(paper ? c.phi_paper : c.phi_mobile, kPi / 20, "phi in its own convention");
    expect_rel(paper ? c.phi_mobile : c.phi_paper, paper ? kPi / 20 * 2.06 / 4.06 : kPi / 20 * 4.06 / 2.06,
               "phi in the other convention");
  }
}

// A start file reports both conventions for its packing (sim::scene_from_file): X0 = 2 d,
// Y0 = d, one small and one large sphere, two wall spheres per wall, the bottom plane at
// z = 3 mm and the top plane H = 2.5 d above it. Z0 = H (the bottom wall is moved to z = 0),
// phi_mobile = (pi/6) 2.06 d^3 / (2 d^2 H) = 2.06 pi / 30, phi_paper = (pi/6)(2.06 + 2) d^3 / (2 d^2 H)
// = 4.06 pi / 30, and phi is the one of scene.phi_convention. LAMMPS data and extended XYZ.
TEST(Observables, StartFileSceneReportsBothPhiConventions) {
  const double d = 0.01, zb = 0.003, height = 2.5 * d;
  StartConfig sc;
  auto add = [&](std::int32_t type, double diameter, double x, double y, double z) {
    sc.id.push_back(static_cast<std::int64_t>(sc.id.size()) + 1);
    sc.type.push_back(type);
    sc.diameter.push_back(diameter);
    sc.density.push_back(1e-3 / (kPi / 6 * diameter * diameter * diameter));  // 1 g each
    for (double v : {x, y, z}) sc.position.push_back(v);
    for (int a = 0; a < 3; ++a) {
      sc.velocity.push_back(0.0);
      sc.omega.push_back(0.0);
    }
  };
  add(1, 0.9 * d, 0.5 * d, 0.5 * d, zb + 1.0 * d);  // small
  add(2, 1.1 * d, 1.5 * d, 0.5 * d, zb + 1.4 * d);  // large
  add(3, d, 0.5 * d, 0.5 * d, zb);
  add(3, d, 1.5 * d, 0.5 * d, zb);
  add(4, d, 0.5 * d, 0.5 * d, zb + height);
  add(4, d, 1.5 * d, 0.5 * d, zb + height);
  sc.lo[0] = sc.lo[1] = sc.lo[2] = 0.0;
  sc.hi[0] = 2 * d;
  sc.hi[1] = d;
  sc.hi[2] = zb + height + d;
  const std::string data = scratch("hand.data").string(), xyz = scratch("hand.xyz").string();
  write_lammps_data(data, sc, UnitSystem::si, "hand-made packing");
  write_extxyz(xyz, sc, "hand-made packing");
  const double phi_mobile = 2.06 * kPi / 30, phi_paper = 4.06 * kPi / 30;
  for (const std::string format : {"lammps", "extxyz"})
    for (const std::string convention : {"paper", "mobile"}) {
      SCOPED_TRACE(format + " " + convention);
      Config c;
      c.contact.model = "ch";
      c.d = d;
      c.start_file = format == "lammps" ? data : xyz;
      c.start_format = format;
      c.phi_convention = convention;
      validate(c);
      const Scene s = scene_from_file(c);
      EXPECT_EQ(s.p.n_mobile, 2u);
      EXPECT_EQ(s.p.n_bottom, 2u);
      EXPECT_EQ(s.p.n_top, 2u);
      expect_rel(c.box_x, 2 * d, "X0");
      expect_rel(c.box_y, d, "Y0");
      EXPECT_NEAR(c.z0, height, 1e-15) << "Z0";  // (zb + H) - zb: one rounding of 0.028 m
      expect_rel(c.phi_mobile, phi_mobile * height / c.z0, "phi_mobile");
      expect_rel(c.phi_paper, phi_paper * height / c.z0, "phi_paper");
      expect_rel(c.phi, convention == "paper" ? c.phi_paper : c.phi_mobile, "phi in scene.phi_convention");
      EXPECT_NEAR(c.phi_paper, phi_paper, 1e-12);
      EXPECT_NEAR(c.phi_mobile, phi_mobile, 1e-12);
    }
  remove_scratch(data);
  remove_scratch(xyz);
}
