// tests/quakes/test_diagram.cpp -- runs grouped into state-diagram points: the grouping
// function on hand-made runs (means and standard errors by hand, the majority regime, the
// order of the rows, duplicate seeds), and `quakes diagram` end to end on synthetic records
// and on the committed demo record, whose row must hold the numbers of `quakes summary`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "quakes/analysis/diagram.h"
#include "quakes/analysis/errors.h"
#include "quakes/io/run.h"
#include "synthetic.h"
#include "test_util.h"

using quakes::GridPoint;
using quakes::group_runs;
using quakes::RunPoint;
using testutil::expect_one_line_error;
using testutil::Json;
using testutil::kDemoRecord;
using testutil::kQuakes;
using testutil::parse_json;
using testutil::run;
using testutil::TempDir;

namespace {

RunPoint sh_run(double phi, double sl, std::uint64_t seed) {
  RunPoint r;
  r.file = "phi" + std::to_string(phi) + "_sl" + std::to_string(sl) + "_s" + std::to_string(seed) + ".h5";
  r.phi = phi;
  r.model = "sh";
  r.control_name = "Sl";
  r.control = sl;
  r.seed = seed;
  r.regime = "type_I_quaking";
  r.strain_span = 3;
  return r;
}

// The three seeds of one point, numbers chosen to be averaged by hand.
std::vector<RunPoint> three_seeds() {
  std::vector<RunPoint> v = {sh_run(0.67101, 0.01, 3), sh_run(0.67099, 0.01, 1), sh_run(0.671, 0.01, 2)};
  const double nC[] = {4, 5, 6}, rho[] = {100, 200, 600}, corr[] = {-0.9, -0.8, -0.7}, frac[] = {0.01, 0.02, 0.06};
  const double span[] = {3, 2, 4};
  const std::size_t t1[] = {3, 4, 8}, t2[] = {0, 1, 0};
  const char* regime[] = {"type_I_quaking", "mixed", "type_I_quaking"};
  const bool steady[] = {true, true, false}, qs[] = {true, false, true};
  for (std::size_t k = 0; k < 3; ++k) {
    v[k].mean_nC = nC[k];
    v[k].mean_rhoEE = rho[k];
    v[k].corr = corr[k];
    v[k].cdf0 = 0.1;
    v[k].frac_below = frac[k];
    v[k].n_type1 = t1[k];
    v[k].n_type2 = t2[k];
    v[k].regime = regime[k];
    v[k].steady = steady[k];
    v[k].quasi_static = qs[k];
    v[k].strain_span = span[k];
  }
  return v;
}

}  // namespace

TEST(Diagram, MeansAndStandardErrorsByHand) {
  const std::vector<GridPoint> g = group_runs(three_seeds());
  ASSERT_EQ(g.size(), 1u);
  const GridPoint& p = g[0];
  EXPECT_EQ(p.phi, 0.671);
  EXPECT_NEAR(p.phi_mean, 0.671, 1e-15);
  EXPECT_EQ(p.model, "sh");
  EXPECT_EQ(p.control_name, "Sl");
  EXPECT_EQ(p.control, 0.01);
  EXPECT_EQ(p.n_seeds, 3u);
  // n_C 4, 5, 6: sd 1, se 1 / sqrt(3).
  EXPECT_DOUBLE_EQ(p.nC.mean, 5.0);
  EXPECT_NEAR(p.nC.se, 0.5773502691896258, 1e-15);
  // rho_EE 100, 200, 600: deviations -200, -100, 300, sd^2 = 140000 / 2, se = sqrt(70000 / 3).
  EXPECT_DOUBLE_EQ(p.rhoEE.mean, 300.0);
  EXPECT_NEAR(p.rhoEE.se, 152.75252316519467, 1e-12);
  EXPECT_NEAR(p.corr.mean, -0.8, 1e-15);
  EXPECT_NEAR(p.corr.se, 0.1 / std::sqrt(3.0), 1e-15);
  EXPECT_DOUBLE_EQ(p.cdf0.mean, 0.1);
  EXPECT_NEAR(p.cdf0.se, 0.0, 1e-16);  // 0.1 three times: no spread, up to the rounding of the sum
  // frac 0.01, 0.02, 0.06: deviations -0.02, -0.01, 0.03, sd^2 = 0.0014 / 2.
  EXPECT_NEAR(p.frac_below.mean, 0.03, 1e-16);
  EXPECT_NEAR(p.frac_below.se, std::sqrt(0.0007 / 3), 1e-15);
  EXPECT_EQ(p.n_type1_total, 15u);
  EXPECT_DOUBLE_EQ(p.n_type1_mean, 5.0);
  EXPECT_EQ(p.n_type2_total, 1u);
  EXPECT_DOUBLE_EQ(p.n_type2_mean, 1.0 / 3.0);
  EXPECT_EQ(p.regime, "type_I_quaking");
  EXPECT_EQ(p.regime_agree, 2u);
  EXPECT_EQ(p.n_steady, 2u);
  EXPECT_EQ(p.n_quasi_static, 2u);
  EXPECT_DOUBLE_EQ(p.strain_span_mean, 3.0);
  EXPECT_EQ(p.strain_span_min, 2.0);
  EXPECT_EQ(p.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
}

TEST(Diagram, OneSeedHasNaNStandardErrors) {
  std::vector<RunPoint> v = three_seeds();
  v.resize(1);
  const std::vector<GridPoint> g = group_runs(v);
  ASSERT_EQ(g.size(), 1u);
  const GridPoint& p = g[0];
  EXPECT_EQ(p.n_seeds, 1u);
  EXPECT_EQ(p.nC.mean, 4.0);
  EXPECT_EQ(p.rhoEE.mean, 100.0);
  EXPECT_EQ(p.corr.mean, -0.9);
  for (const quakes::MeanSe* m : {&p.nC, &p.rhoEE, &p.corr, &p.cdf0, &p.frac_below}) EXPECT_TRUE(std::isnan(m->se));
  EXPECT_EQ(p.regime_agree, 1u);
  EXPECT_EQ(p.seeds, (std::vector<std::uint64_t>{3}));
}

TEST(Diagram, MajorityRegimeAndTiesToTheFirstName) {
  EXPECT_EQ(quakes::majority({"mixed", "type_II_quaking", "type_II_quaking"}),
            (std::pair<std::string, std::size_t>{"type_II_quaking", 2}));
  EXPECT_EQ(quakes::majority({"type_II_quaking", "mixed"}), (std::pair<std::string, std::size_t>{"mixed", 1}));
  std::vector<RunPoint> v;
  const char* regime[] = {"type_I_quaking", "full_friction", "type_I_quaking", "full_friction"};
  for (std::uint64_t s = 0; s < 4; ++s) {
    v.push_back(sh_run(0.622, 1, s + 1));
    v.back().regime = regime[s];
  }
  const std::vector<GridPoint> g = group_runs(v);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].regime, "full_friction");
  EXPECT_EQ(g[0].regime_agree, 2u);
}

TEST(Diagram, RowsSortedByModelPhiAndControl) {
  std::vector<RunPoint> v = {sh_run(0.622, 1, 1), sh_run(0.671, 0.01, 1), sh_run(0.622, 0.1, 1), sh_run(0.622, 1, 2)};
  RunPoint ch = sh_run(0.64, 1, 1);
  ch.model = "ch";
  ch.control_name = "mu0";
  RunPoint fl = sh_run(0.6, 0, 1);
  fl.model = "frictionless";
  fl.control_name = "none";
  v.push_back(fl);
  v.push_back(ch);
  const std::vector<GridPoint> g = group_runs(v);
  ASSERT_EQ(g.size(), 5u);
  const std::vector<std::tuple<std::string, double, double, std::size_t>> want = {
      {"ch", 0.64, 1, 1}, {"frictionless", 0.6, 0, 1}, {"sh", 0.622, 0.1, 1}, {"sh", 0.622, 1, 2}, {"sh", 0.671, 0.01, 1}};
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_EQ(g[k].model, std::get<0>(want[k])) << k;
    EXPECT_EQ(g[k].phi, std::get<1>(want[k])) << k;
    EXPECT_EQ(g[k].control, std::get<2>(want[k])) << k;
    EXPECT_EQ(g[k].n_seeds, std::get<3>(want[k])) << k;
  }
  EXPECT_EQ(g[1].control_name, "none");
  EXPECT_EQ(g[0].control_name, "mu0");
}

TEST(Diagram, PhiGroupedOnFourDecimals) {
  EXPECT_EQ(quakes::grid_phi(0.67104), 0.671);
  EXPECT_EQ(quakes::grid_phi(0.67096), 0.671);
  EXPECT_EQ(quakes::grid_phi(0.67106), 0.6711);
  const std::vector<GridPoint> g = group_runs({sh_run(0.67104, 1, 1), sh_run(0.67096, 1, 2), sh_run(0.67106, 1, 3)});
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].phi, 0.671);
  EXPECT_EQ(g[0].seeds, (std::vector<std::uint64_t>{1, 2}));
  EXPECT_NEAR(g[0].phi_mean, 0.671, 1e-15);
  EXPECT_EQ(g[1].phi, 0.6711);
  EXPECT_EQ(g[1].phi_mean, 0.67106);
}

TEST(Diagram, SameSeedTwiceAtOnePointIsRefusedNamingBothFiles) {
  RunPoint a = sh_run(0.671, 0.01, 7), b = a;
  a.file = "campaign/a/run.h5";
  b.file = "campaign/b/run.h5";
  try {
    group_runs({a, sh_run(0.671, 0.01, 8), b});
    FAIL() << "expected an InputError";
  } catch (const quakes::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("campaign/a/run.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("campaign/b/run.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("same seed 7"), std::string::npos) << m;
    EXPECT_NE(m.find("phi 0.671, model sh, Sl 0.01"), std::string::npos) << m;
  }
  // The same seed at another point is another run.
  EXPECT_EQ(group_runs({a, sh_run(0.671, 0.1, 7)}).size(), 2u);
}

// ---------------------------------------------------------------------------------------
// `quakes diagram` end to end.

namespace {

struct Csv {
  std::string comments;                               // the '#' lines
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;  // column -> cell
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

Csv parse_csv(const std::string& text) {
  Csv c;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    if (line.rfind("#", 0) == 0) {
      c.comments += line + "\n";
    } else if (c.header.empty()) {
      c.header = split(line);
    } else {
      const std::vector<std::string> cells = split(line);
      EXPECT_EQ(cells.size(), c.header.size()) << line;
      std::map<std::string, std::string> row;
      for (std::size_t k = 0; k < cells.size() && k < c.header.size(); ++k) row[c.header[k]] = cells[k];
      c.rows.push_back(row);
    }
  }
  return c;
}

double num(const std::map<std::string, std::string>& row, const std::string& column) {
  return std::strtod(row.at(column).c_str(), nullptr);
}

Json summary_of(const std::string& record, const TempDir& dir) {
  const auto r = run(kQuakes + " summary --json " + record, dir);
  EXPECT_EQ(r.rc, 0) << r.err;
  return parse_json(r.out);
}

std::vector<formats::Parameter> point_parameters(const std::string& phi, const std::string& model,
                                                 const std::string& control_key, const std::string& control,
                                                 const std::string& seed) {
  std::vector<formats::Parameter> p = {{"derived", "phi", phi, "1"}, {"contact", "model", model, ""},
                                       {"protocol", "wall_speed", "0.001", "m/s"}};
  if (!control_key.empty()) p.push_back({"contact", control_key, control, "1"});
  if (!seed.empty()) p.push_back({"protocol", "seed", seed, "1"});
  return p;
}

synth::SawtoothSpec diagram_sawtooth() {
  synth::SawtoothSpec s;
  s.n = 6000;
  s.drift = -2e-4;
  s.rho_base = 20;
  s.rho_rise = 0.1;
  return s;
}

}  // namespace

TEST(DiagramCli, DemoRecordGivesTheNumbersOfSummary) {
  TempDir dir;
  const auto r = run(kQuakes + " diagram " + kDemoRecord + " -o " + dir.file("diagram.csv"), dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  const std::string text = testutil::read_file(dir.file("diagram.csv"));
  std::printf("quakes diagram on the demo record:\n%s", text.c_str());
  const Csv c = parse_csv(text);
  ASSERT_EQ(c.rows.size(), 1u);
  const auto& row = c.rows[0];
  const Json s = summary_of(kDemoRecord, dir);

  EXPECT_NE(c.comments.find("# quakes diagram, toolkit " + s["toolkit_version"].str + "\n"), std::string::npos);
  EXPECT_NE(c.comments.find("# input " + kDemoRecord + " (sha256 " + s["input_sha256"].str + ", " +
                            std::to_string(static_cast<long long>(s["input_bytes"].num)) + " bytes)\n"),
            std::string::npos)
      << c.comments;
  EXPECT_NE(c.comments.find("# [regime] quake_fraction = 0.005 (1)\n"), std::string::npos);
  EXPECT_NE(c.comments.find("# [steady] window = 1 (1)\n"), std::string::npos);

  const quakes::Run record = quakes::read_run(kDemoRecord);
  EXPECT_EQ(row.at("phi"), "0.671");
  EXPECT_EQ(num(row, "phi_mean"), quakes::parameter_number(record, "derived", "phi"));
  EXPECT_EQ(*quakes::find_parameter(record, "contact", "slipperiness"), "0.01");
  EXPECT_EQ(*quakes::find_parameter(record, "protocol", "seed"), "7");
  EXPECT_EQ(row.at("model"), "sh");
  EXPECT_EQ(row.at("control_name"), "Sl");
  EXPECT_EQ(row.at("control"), "0.01");
  EXPECT_EQ(row.at("n_seeds"), "1");
  EXPECT_EQ(row.at("seeds"), "7");
  // The steady final-window means (summary's steady.mean_nC, not its whole-run mean_nC).
  EXPECT_EQ(num(row, "mean_nC"), s["steady"]["mean_nC"].num);
  EXPECT_EQ(num(row, "mean_rhoEE"), s["steady"]["mean_rhoEE"].num);
  EXPECT_EQ(num(row, "corr_drho_dn"), s["corr_drho_dn"].num);
  EXPECT_EQ(num(row, "cdf_drho_at_zero"), s["cdf_drho_at_zero"].num);
  EXPECT_EQ(num(row, "frac_drho_below_minus_0p1"), s["frac_drho_below_minus_0p1"].num);
  for (const char* se : {"se_nC", "se_rhoEE", "se_corr_drho_dn", "se_cdf_drho_at_zero", "se_frac_drho_below_minus_0p1"})
    EXPECT_EQ(row.at(se), "nan") << se;
  EXPECT_EQ(num(row, "n_type1_total"), s["n_type1"].num);
  EXPECT_EQ(num(row, "n_type1_mean"), s["n_type1"].num);
  EXPECT_EQ(num(row, "n_type2_total"), s["n_type2"].num);
  EXPECT_EQ(num(row, "n_type2_mean"), s["n_type2"].num);
  EXPECT_EQ(row.at("regime"), s["regime"].str);
  EXPECT_EQ(row.at("regime_agree"), "1");
  EXPECT_EQ(row.at("n_steady"), s["steady"]["steady"].b ? "1" : "0");
  EXPECT_EQ(row.at("n_quasi_static"), s["quasi_static"]["quasi_static"].b ? "1" : "0");
  EXPECT_EQ(num(row, "strain_span_mean"), s["strain_last"].num - s["strain_first"].num);
  EXPECT_EQ(num(row, "strain_span_min"), s["strain_last"].num - s["strain_first"].num);

  // Without -o the same text goes to stdout.
  const auto r2 = run(kQuakes + " diagram " + kDemoRecord, dir);
  ASSERT_EQ(r2.rc, 0) << r2.err;
  EXPECT_EQ(r2.out, text);
}

TEST(DiagramCli, DemoRecordTwiceIsTheSameSeedAndRefused) {
  TempDir dir;
  const std::string copy = dir.file("copy_of_demo.h5");
  std::filesystem::copy_file(kDemoRecord, copy);
  const auto r = run(kQuakes + " diagram " + kDemoRecord + " " + copy + " -o " + dir.file("diagram.csv"), dir);
  expect_one_line_error(r, 2, "same seed 7");
  EXPECT_NE(r.err.find(kDemoRecord), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(copy), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("diagram.csv")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("diagram.csv.tmp")));
}

TEST(DiagramCli, RecordsWithoutTheirPointAreRefusedNamingFileAndKey) {
  TempDir dir;
  const synth::Series s = synth::sawtooth(1, diagram_sawtooth());
  struct Case {
    const char* name;
    std::vector<formats::Parameter> params;
    const char* part;
  };
  const Case cases[] = {
      {"no_phi.h5", {}, "no parameter /parameters/derived/phi"},
      {"no_model.h5", {{"derived", "phi", "0.622", "1"}}, "no parameter /parameters/contact/model"},
      {"no_sl.h5", point_parameters("0.622", "sh", "", "", "1"), "no parameter /parameters/contact/slipperiness"},
      {"no_seed.h5", point_parameters("0.622", "ch", "mu0", "1", ""), "no parameter /parameters/protocol/seed"},
      {"bad_model.h5", point_parameters("0.622", "hertz", "", "", "1"), "contact/model is 'hertz'"},
      {"bad_phi.h5", point_parameters("dense", "sh", "slipperiness", "1", "1"), "derived/phi is 'dense'"},
  };
  for (const Case& c : cases) {
    synth::write_record(dir.file(c.name), s, 50, 0.9, c.params);
    const auto r = run(kQuakes + " diagram " + dir.file(c.name) + " -o " + dir.file("d.csv"), dir);
    expect_one_line_error(r, 4, c.part);
    EXPECT_NE(r.err.find(dir.file(c.name)), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("d.csv"))) << c.name;
  }
}

TEST(DiagramCli, SyntheticSeedsCombineIntoTheirPoints) {
  TempDir dir;
  const std::string a = dir.file("sh_s1.h5"), b = dir.file("sh_s2.h5"), c = dir.file("ch_s1.h5"),
                    f = dir.file("fl_s1.h5");
  synth::write_record(a, synth::sawtooth(11, diagram_sawtooth()), 50, 0.9,
                      point_parameters("0.6220001", "sh", "slipperiness", "1", "1"));
  synth::write_record(b, synth::sawtooth(12, diagram_sawtooth()), 50, 0.9,
                      point_parameters("0.6219999", "sh", "slipperiness", "1", "2"));
  synth::write_record(c, synth::sawtooth(13, diagram_sawtooth()), 50, 0.9,
                      point_parameters("0.622", "ch", "mu0", "0.5", "1"));
  synth::write_record(f, synth::sawtooth(14, diagram_sawtooth()), 50, 0.9,
                      point_parameters("0.64", "frictionless", "", "", "1"));
  const auto r = run(kQuakes + " diagram --detect.threshold=6 " + a + " " + b + " " + c + " " + f, dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const Csv csv = parse_csv(r.out);
  EXPECT_NE(csv.comments.find("# records: 4, grid points: 3\n"), std::string::npos) << csv.comments;
  EXPECT_NE(csv.comments.find("# [detect] threshold = 6 (1)\n"), std::string::npos);
  ASSERT_EQ(csv.rows.size(), 3u);
  EXPECT_EQ(csv.rows[0].at("model"), "ch");
  EXPECT_EQ(csv.rows[0].at("control_name"), "mu0");
  EXPECT_EQ(csv.rows[0].at("control"), "0.5");
  EXPECT_EQ(csv.rows[1].at("model"), "frictionless");
  EXPECT_EQ(csv.rows[1].at("control_name"), "none");
  EXPECT_EQ(csv.rows[1].at("control"), "0");
  const auto& sh = csv.rows[2];
  EXPECT_EQ(sh.at("phi"), "0.622");
  EXPECT_EQ(sh.at("n_seeds"), "2");
  EXPECT_EQ(sh.at("seeds"), "1 2");

  // Two seeds: the mean of the two summaries, se = |x1 - x2| / 2 (sd = |x1 - x2| / sqrt(2)).
  const auto run_summary = [&](const std::string& record) {
    const auto s = run(kQuakes + " summary --json --detect.threshold=6 " + record, dir);
    EXPECT_EQ(s.rc, 0) << s.err;
    return parse_json(s.out);
  };
  const Json s1 = run_summary(a), s2 = run_summary(b);
  const auto expect_pair = [&](const std::string& mean, const std::string& se, double x1, double x2) {
    EXPECT_DOUBLE_EQ(num(sh, mean), (x1 + x2) / 2) << mean;
    EXPECT_NEAR(num(sh, se), std::fabs(x1 - x2) / 2, 1e-12 * (std::fabs(x1) + std::fabs(x2))) << se;
  };
  expect_pair("mean_nC", "se_nC", s1["steady"]["mean_nC"].num, s2["steady"]["mean_nC"].num);
  expect_pair("mean_rhoEE", "se_rhoEE", s1["steady"]["mean_rhoEE"].num, s2["steady"]["mean_rhoEE"].num);
  for (const std::string c : {"corr_drho_dn", "cdf_drho_at_zero", "frac_drho_below_minus_0p1"})
    expect_pair(c, "se_" + c, s1[c].num, s2[c].num);
  EXPECT_EQ(num(sh, "n_type1_total"), s1["n_type1"].num + s2["n_type1"].num);
  EXPECT_EQ(num(sh, "n_type2_total"), s1["n_type2"].num + s2["n_type2"].num);
  // The majority of two: their regime if they agree, else the first name of the two.
  const std::string g1 = s1["regime"].str, g2 = s2["regime"].str;
  EXPECT_EQ(sh.at("regime"), std::min(g1, g2));
  EXPECT_EQ(sh.at("regime_agree"), g1 == g2 ? "2" : "1");
}

TEST(DiagramCli, HelpListsTheSummaryOptions) {
  TempDir dir;
  const auto r = run(kQuakes + " diagram --help", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("usage: quakes diagram [options] RECORD..."), std::string::npos) << r.out;
  for (const char* opt : {"--output", "--increments.dt_q", "--detect.threshold", "--regime.quake_fraction", "--steady.window"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  const auto u = run(kQuakes + " --help", dir);
  ASSERT_EQ(u.rc, 0);
  EXPECT_NE(u.out.find("  diagram "), std::string::npos) << u.out;
}

TEST(Diagram, AnotherWallSpeedIsAnotherPointEvenAtTheSameSeed) {
  RunPoint slow = sh_run(0.622, 1, 1), fast = sh_run(0.622, 1, 1);
  slow.wall_speed = 0.001;
  fast.wall_speed = 0.01;
  const std::vector<GridPoint> g = group_runs({fast, slow});  // same phi, Sl and seed
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].wall_speed, 0.001);  // sorted by U last
  EXPECT_EQ(g[1].wall_speed, 0.01);
  EXPECT_EQ(g[0].n_seeds, 1u);
}
