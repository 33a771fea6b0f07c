// tests/quakes/test_cli.cpp -- the `quakes` command end to end on synthetic records written
// through formats::RecordWriter: every subcommand's output, the regime labels of known
// series, a regenerated catalog identical byte for byte, and every bad input refused with
// one line, its exit code and no output file left behind.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "formats/catalog.h"
#include "quakes/io/run.h"
#include "synthetic.h"
#include "test_util.h"

using namespace testutil;

namespace {

synth::SawtoothSpec cli_sawtooth(double down_share) {
  synth::SawtoothSpec s;
  s.n = 6000;
  s.down_share = down_share;
  s.drift = down_share > 0.5 ? 2e-4 : -2e-4;
  s.rho_base = 20;
  s.rho_rise = 0.1;  // drops of ~11 Pa against a mean of ~25 Pa: well past -0.1 of the mean
  return s;
}

std::size_t count_lines(const std::string& s, bool skip_comments) {
  std::size_t n = 0, start = 0;
  while (start < s.size()) {
    std::size_t end = s.find('\n', start);
    if (end == std::string::npos) end = s.size();
    if (!(skip_comments && s[start] == '#')) ++n;
    start = end + 1;
  }
  return n;
}

}  // namespace

TEST(Cli, ReadRunKeepsTheShearStageAndItsClocks) {
  TempDir dir;
  const synth::Series s = synth::sawtooth(1, cli_sawtooth(0.0));
  synth::write_record(dir.file("r.h5"), s);
  const quakes::Run r = quakes::read_run(dir.file("r.h5"));
  EXPECT_EQ(r.n_samples_total, s.n_C.size() + 5);
  ASSERT_EQ(r.n_C.size(), s.n_C.size());
  EXPECT_EQ(r.n_C, s.n_C);
  EXPECT_EQ(r.strain, s.strain);
  EXPECT_EQ(r.time, s.time);
  EXPECT_EQ(r.step.front(), 500);
  EXPECT_EQ(r.snapshot_steps.size(), (s.n_C.size() + 49) / 50);
  EXPECT_DOUBLE_EQ(r.volume, 0.06 * 0.04 * 0.1);
  EXPECT_EQ(r.z0_source, "parameters/derived/z0");
}

TEST(Cli, DetectFindsThePlantedEventsWithSnapshots) {
  TempDir dir;
  const synth::Series s = synth::sawtooth(2, cli_sawtooth(0.5));
  synth::write_record(dir.file("r.h5"), s);
  const auto r = run(kQuakes + " detect " + dir.file("r.h5"), dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(count_lines(r.out, true), s.at.size() + 1);  // header row + one per event
  EXPECT_NE(r.out.find("# [detect] threshold = 5 (1)"), std::string::npos);
  EXPECT_NE(r.out.find("# input_sha256 = "), std::string::npos);
  // Row of the first event: t- is one sample before the planted jump, snapshot_before the
  // last snapshot (every 50 samples) at or before it.
  const std::size_t header = r.out.find("index_minus,");
  const std::size_t row = r.out.find('\n', header) + 1;
  long long im = 0, ip = 0;
  ASSERT_EQ(std::sscanf(r.out.c_str() + row, "%lld,%lld", &im, &ip), 2);
  EXPECT_EQ(static_cast<std::size_t>(ip), s.at[0]);
  const std::string line = r.out.substr(row, r.out.find('\n', row) - row);
  const auto last_commas = [&](int k) {
    std::size_t pos = line.size();
    for (int i = 0; i < k; ++i) pos = line.rfind(',', pos - 1);
    return line.substr(pos + 1);
  };
  EXPECT_EQ(std::stoll(last_commas(5)), im / 50);                // snapshot_before
  EXPECT_EQ(std::stoll(last_commas(4)), (ip + 49) / 50);         // snapshot_after
  EXPECT_EQ(std::stoll(last_commas(3)), 500 + 100 * 50 * (im / 50));  // its step
  EXPECT_EQ(last_commas(1), "-1");                                // no event windows: no window
}

TEST(Cli, SummaryJsonAndRegimeLabels) {
  TempDir dir;
  const synth::Series type1 = synth::sawtooth(3, cli_sawtooth(0.0));
  synth::write_record(dir.file("type1.h5"), type1);
  synth::write_record(dir.file("type2.h5"), synth::sawtooth(4, cli_sawtooth(1.0)));
  // unbiased noise at n_C about 4, below the isostatic 6 (above it the label is undetermined)
  synth::Series noise = synth::pure_noise(5, {6000, 0.01, 0, 0});
  for (double& v : noise.n_C) v -= 2.0;
  synth::write_record(dir.file("noise.h5"), noise);
  // the mean n_C of the written shear series, summed here in the plain order
  double sum_nC = 0;
  for (double v : type1.n_C) sum_nC += v;
  const double mean_nC_written = sum_nC / static_cast<double>(type1.n_C.size());
  // Packed but quiet: rho_EE creeps up (F(0) far below 0.5), n_C has no jumps.
  synth::Series quiet = synth::pure_noise(6, {6000, 0.01, 0, 0});
  for (std::size_t i = 0; i < quiet.rho_EE.size(); ++i) quiet.rho_EE[i] += 0.01 * static_cast<double>(i);
  synth::write_record(dir.file("friction.h5"), quiet, 50, 0.9);
  synth::write_record(dir.file("slipping.h5"), quiet, 50, 0.2);

  const auto r = run(kQuakes + " summary --json " + dir.file("type1.h5") + " " + dir.file("type2.h5") + " " +
                         dir.file("noise.h5") + " " + dir.file("friction.h5") + " " + dir.file("slipping.h5"),
                     dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  std::vector<Json> runs;
  std::size_t start = 0;
  while (start < r.out.size()) {
    const std::size_t end = r.out.find('\n', start);
    runs.push_back(parse_json(r.out.substr(start, end - start)));
    start = end + 1;
  }
  ASSERT_EQ(runs.size(), 5u);
  for (const Json& j : runs)
    for (const char* k : {"n_events", "n_type1", "n_type2", "regime", "corr_drho_dn", "cdf_drho_at_zero",
                          "frac_drho_below_minus_0p1", "mean_nC", "mean_rhoEE", "max_inertia_number", "parameters",
                          "input_sha256", "toolkit_version"})
      EXPECT_TRUE(j.has(k)) << k;
  EXPECT_EQ(runs[0]["regime"].str, "type_I_quaking");
  EXPECT_EQ(runs[0]["n_type2"].num, 0);
  EXPECT_GT(runs[0]["n_type1"].num, 30);
  EXPECT_GT(runs[0]["frac_drho_below_minus_0p1"].num, 0.01);
  EXPECT_EQ(runs[1]["regime"].str, "type_II_quaking");
  EXPECT_EQ(runs[2]["regime"].str, "fully_unjammed");
  EXPECT_NEAR(runs[2]["cdf_drho_at_zero"].num, 0.5, 0.05);
  EXPECT_EQ(runs[2]["n_events"].num, 0);
  EXPECT_EQ(runs[3]["regime"].str, "full_friction");
  EXPECT_EQ(runs[4]["regime"].str, "free_slipping");
  EXPECT_DOUBLE_EQ(runs[0]["max_inertia_number"].num, 1e-4);
  EXPECT_NEAR(runs[0]["mean_nC"].num, mean_nC_written, 1e-12 * mean_nC_written);
  const Json& p = runs[0]["parameters"];
  EXPECT_EQ(p["detect"]["threshold"].num, 5);
  EXPECT_EQ(p["increments"]["dt_q"].num, 0.006);
  EXPECT_EQ(p["regime"]["quake_fraction"].num, 0.005);
  EXPECT_EQ(p["derived"]["lag"].num, 12);

  // A parameter given on the command line is used and stored.
  const auto r2 = run(kQuakes + " summary --json --detect.threshold=7 " + dir.file("type1.h5"), dir);
  ASSERT_EQ(r2.rc, 0) << r2.err;
  EXPECT_EQ(parse_json(r2.out)["parameters"]["detect"]["threshold"].num, 7);

  const auto reg = run(kQuakes + " regime " + dir.file("type2.h5"), dir);
  ASSERT_EQ(reg.rc, 0) << reg.err;
  const Json g = parse_json(reg.out);
  EXPECT_EQ(g["regime"].str, "type_II_quaking");
  EXPECT_TRUE(g["quaking"].b);
  EXPECT_NE(g["reason"].str.find("quaking"), std::string::npos);
}

TEST(Cli, IncrementsSpectrumAndStats) {
  TempDir dir;
  const synth::Series s = synth::sawtooth(7, cli_sawtooth(0.3));
  synth::write_record(dir.file("r.h5"), s);

  const auto inc = run(kQuakes + " increments " + dir.file("r.h5") + " --series " + dir.file("inc.csv") + " --cdf " +
                           dir.file("cdf.csv"),
                       dir);
  ASSERT_EQ(inc.rc, 0) << inc.err;
  const Json i = parse_json(inc.out);
  EXPECT_EQ(i["lag"].num, 12);
  EXPECT_EQ(i["n_increments"].num, 6000 - 12);
  EXPECT_GE(i["cdf_drho_ci_high"].num, i["cdf_drho_at_zero"].num);
  EXPECT_LE(i["cdf_drho_ci_low"].num, i["cdf_drho_below_zero"].num);
  EXPECT_LT(i["corr_drho_dn"].num, 1.0);
  EXPECT_EQ(count_lines(testutil::read_file(dir.file("inc.csv")), true), 6000 - 12 + 1);
  EXPECT_GT(count_lines(testutil::read_file(dir.file("cdf.csv")), true), 100u);

  const auto sp = run(kQuakes + " spectrum " + dir.file("r.h5") + " -o " + dir.file("psd.csv"), dir);
  ASSERT_EQ(sp.rc, 0) << sp.err;
  const std::string psd = testutil::read_file(dir.file("psd.csv"));
  EXPECT_NE(psd.find("f_Hz,f_per_strain,S_n_C_per_Hz,S_n_C_per_strain,S_rho_EE_per_Hz,S_rho_EE_per_strain,"
                     "S_shear_stress_per_Hz,S_shear_stress_per_strain"),
            std::string::npos);
  // 8 segments of 6000 / 4.5 = 1333 samples: 667 one-sided bins plus the header row.
  EXPECT_EQ(count_lines(psd, true), 1333 / 2 + 1 + 1);
  double var = 0, seg = 0, integral = 0;
  std::sscanf(psd.c_str() + psd.find("# [derived] variance_shear_stress = ") + 36, "%lf", &var);
  std::sscanf(psd.c_str() + psd.find("# [derived] segment_variance_shear_stress = ") + 44, "%lf", &seg);
  std::sscanf(psd.c_str() + psd.find("# [derived] integral_shear_stress = ") + 36, "%lf", &integral);
  EXPECT_NEAR(var, 1.0, 0.1);  // white shear stress of unit variance
  EXPECT_NEAR(integral / seg, 1.0, 0.05);

  const auto st = run(kQuakes + " stats " + dir.file("r.h5") + " --stats.p_precision=0.1", dir);
  ASSERT_EQ(st.rc, 0) << st.err;
  const Json j = parse_json(st.out);
  EXPECT_EQ(j["n_events"].num, static_cast<double>(s.at.size()));
  for (const char* q : {"abs_dn_C", "energy_drop", "duration", "waiting_time"}) {
    const Json& x = j["quantities"][q];
    EXPECT_EQ(x["ccdf"]["x"].items.size(), x["ccdf"]["p"].items.size()) << q;
    EXPECT_EQ(x["ccdf"]["p"].items.front().num, 1.0) << q;
    EXPECT_TRUE(x["fit"].has("fitted")) << q;
  }
  const Json& fit = j["quantities"]["abs_dn_C"]["fit"];
  ASSERT_TRUE(fit["fitted"].b);
  EXPECT_GT(fit["alpha"].num, 1.0);
  EXPECT_GE(fit["p_value"].num, 0.0);
  EXPECT_TRUE(fit["vs_exponential"].has("favours"));
  EXPECT_EQ(j["energy_unit"].str, "J");
  EXPECT_EQ(j["threshold_sweep"].items.size(), 6u);
  EXPECT_TRUE(j["b_value"].has("fitted"));
  EXPECT_EQ(j["parameters"]["stats"]["p_precision"].num, 0.1);
}

TEST(Cli, CatalogRegeneratedIsIdentical) {
  TempDir dir;
  const synth::Series s = synth::sawtooth(8, cli_sawtooth(0.5));
  synth::write_record(dir.file("r.h5"), s);
  auto r = run(kQuakes + " catalog " + dir.file("r.h5") + " -o " + dir.file("a.h5"), dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  r = run(kQuakes + " catalog " + dir.file("r.h5") + " -o " + dir.file("b.h5") + " --csv " + dir.file("b.csv"), dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(testutil::read_file(dir.file("a.h5")) == testutil::read_file(dir.file("b.h5")));
  EXPECT_TRUE(testutil::read_file(dir.file("a.csv")) == testutil::read_file(dir.file("b.csv")));
  const formats::Catalog c = formats::read_catalog(dir.file("a.h5"));
  EXPECT_EQ(c.events.size(), s.at.size());
  EXPECT_EQ(c.input_name, "r.h5");
  EXPECT_EQ(c.input_sha256.size(), 64u);
  EXPECT_EQ(c.input_bytes, static_cast<std::int64_t>(std::filesystem::file_size(dir.file("r.h5"))));
  bool has_threshold = false, has_noise = false;
  for (const auto& p : c.parameters) {
    has_threshold |= p.section == "detect" && p.key == "threshold" && p.value == "5";
    has_noise |= p.section == "derived" && p.key == "noise_scale";
  }
  EXPECT_TRUE(has_threshold);
  EXPECT_TRUE(has_noise);
  for (const auto& e : c.events) {
    EXPECT_LE(e.snapshot_step_before, e.step_minus);
    EXPECT_GE(e.snapshot_step_after, e.step_plus);
    EXPECT_NEAR(e.energy_drop_J, e.energy_drop * 0.06 * 0.04 * 0.1, 1e-12);
  }
  // The CSV twin lists the same events.
  EXPECT_EQ(count_lines(testutil::read_file(dir.file("a.csv")), true), s.at.size() + 1);
  // Different parameters, different catalog.
  r = run(kQuakes + " catalog --detect.threshold=6 " + dir.file("r.h5") + " -o " + dir.file("c.h5"), dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_FALSE(testutil::read_file(dir.file("a.h5")) == testutil::read_file(dir.file("c.h5")));
}

namespace {

// One bad command line after another in dir: each must exit with its code, print one line
// naming the problem, and leave no output behind.
struct Refusals {
  const TempDir& dir;
  std::string good, out;
  synth::Series s;
  void operator()(const std::string& args, int rc, const std::string& part) const {
    SCOPED_TRACE(args);
    const auto r = run(kQuakes + " " + args, dir);
    expect_one_line_error(r, rc, part);
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.h5")));
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.csv")));
  }
};

// Arguments (2).
void refuse_bad_arguments(const Refusals& rf) {
  const auto& check = rf;
  const TempDir& dir = rf.dir;
  const std::string& good = rf.good;
  const std::string& out = rf.out;
  check("summary --json --detect.threshold=-1 -o " + out + " " + good, 2, "detect.threshold must be > 0 (got -1)");
  check("summary --bogus " + good, 2, "unrecognised option '--bogus'");
  // option text holding a placeholder of Boost's messages: refused, not a hang (fuzz/README.md)
  check("summary --x%canonical_option%=1 " + good, 2, "unrecognised option '--x%canonical_option%");
  check("detect --detect.threshold=%value% " + good, 2, "'%value%'");
  check("spectrum --detect.threshold=4 " + good, 2, "unrecognised option");  // not a spectrum option
  check("quake " + good, 2, "unknown command 'quake'");
  check("summary --json", 2, "no input record given");
  check("catalog " + good, 2, "--output (-o) is required");
  check("stats --stats.sweep=3,x " + good, 2, "stats.sweep must be a comma-separated list");
  check("spectrum --spectrum.window=hamming " + good, 2, "spectrum.window must be hann or boxcar");
  // an output that is the input record (issue 11, item 1): refused, the record unchanged
  {
    const std::string before = testutil::read_file(good);
    check("catalog " + good + " -o " + good, 2, "--output (-o) '" + good + "' is the input record");
    check("catalog " + good + " -o " + dir.file("out.h5") + " --csv " + good, 2, "--csv '" + good + "' is the input record");
    check("catalog " + dir.file("good.h5") + " -o " + dir.file("sub/../good.csv") + " --csv " + dir.file("sub/../good.h5"),
          2, "is the input record");  // the same file spelled otherwise
    check("summary --json " + good + " -o " + good, 2, "is the input record");
    check("increments " + good + " --cdf " + good, 2, "--cdf '" + good + "' is the input record");
    check("diagram " + good + " -o " + good, 2, "is the input record");
    EXPECT_EQ(testutil::read_file(good), before);
  }
}

// Files (3).
void refuse_bad_files(const Refusals& rf) {
  const auto& check = rf;
  const TempDir& dir = rf.dir;
  const std::string& good = rf.good;
  const std::string& out = rf.out;
  check("summary --json -o " + out + " " + dir.file("missing.h5"), 3, "missing.h5");
  {
    std::ofstream f(dir.file("text.h5"));
    f << "not an HDF5 file\n";
  }
  check("summary --json -o " + out + " " + dir.file("text.h5"), 3, "not HDF5, truncated or damaged");
  {
    const std::string bytes = testutil::read_file(good);
    std::ofstream f(dir.file("truncated.h5"), std::ios::binary);
    f << bytes.substr(0, bytes.size() / 2);
  }
  check("catalog -o " + dir.file("out.h5") + " " + dir.file("truncated.h5"), 3, "truncated.h5");
  std::filesystem::copy_file(good, dir.file("v2.h5"));
  {
    hid_t f = H5Fopen(dir.file("v2.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    hid_t a = H5Aopen(f, "schema_version", H5P_DEFAULT);
    const int two = 2;
    H5Awrite(a, H5T_NATIVE_INT, &two);
    H5Aclose(a);
    H5Fclose(f);
  }
  check("summary --json -o " + out + " " + dir.file("v2.h5"), 3, "schema_version: expected 1, found 2");
  std::filesystem::copy_file(good, dir.file("no_nc.h5"));
  {
    hid_t f = H5Fopen(dir.file("no_nc.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "/observables/n_C/value", H5P_DEFAULT), 0);
    H5Fclose(f);
  }
  check("stats -o " + out + " " + dir.file("no_nc.h5"), 3, "/observables/n_C/value: dataset is missing");
  check("summary --json -o " + dir.file("no/such/dir/out.json") + " " + good, 3, "cannot create output");
}

// Data (4).
void refuse_bad_data(const Refusals& rf) {
  const auto& check = rf;
  const TempDir& dir = rf.dir;
  const std::string& out = rf.out;
  synth::Series nan = rf.s;
  nan.n_C[17] = std::nan("");
  synth::write_record(dir.file("nan.h5"), nan);
  check("detect -o " + out + " " + dir.file("nan.h5"), 4, "n_C is NaN at shear sample 17");
  synth::Series shortened = rf.s;
  for (auto* v : {&shortened.time, &shortened.strain, &shortened.n_C, &shortened.rho_EE, &shortened.shear_stress})
    v->resize(30);
  synth::write_record(dir.file("short.h5"), shortened);
  check("summary --json -o " + out + " " + dir.file("short.h5"), 4, "too short for increments.dt_q");
  check("summary --json --increments.dt_q=0.01 -o " + out + " " + dir.file("short.h5"), 4, "too short");
  check("spectrum --spectrum.segments=10 -o " + out + " " + dir.file("short.h5"), 4, "at least 8 are needed");
  synth::write_record(dir.file("prep_only.h5"), synth::Series{});
  check("summary --json -o " + out + " " + dir.file("prep_only.h5"), 4, "no shear-stage samples");
}

}  // namespace

TEST(Cli, BadInputIsRefusedWithItsExitCodeAndNoOutput) {
  TempDir dir;
  const synth::Series s = synth::sawtooth(9, cli_sawtooth(0.5));
  const std::string good = dir.file("good.h5");
  synth::write_record(good, s);
  const std::string out = dir.file("out.json");
  const Refusals rf{dir, good, out, s};
  refuse_bad_arguments(rf);
  refuse_bad_files(rf);
  refuse_bad_data(rf);

  // A good file after all that still works, and writes its output.
  const auto ok = run(kQuakes + " summary --json -o " + out + " " + good, dir);
  EXPECT_EQ(ok.rc, 0) << ok.err;
  EXPECT_TRUE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
}
