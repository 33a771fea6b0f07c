// tests/simulator/test_dry_run.cpp -- shearsim --dry-run (the paper scene's derived Z0, both
// phi conventions, rates and step counts, nothing written, bad values refused), the reading
// of checkpoints written before scene.phi_convention existed (mobile convention), and the
// end-of-run quasi-static counters against the record.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "formats/checkpoint.h"
#include "formats/record.h"
#include "simulator/app/run.h"
#include "simulator/protocol/protocol.h"
#include "simulator/record/recorder.h"

#include "tests/simulator/run_helpers.h"

using namespace sim;
namespace fs = std::filesystem;

namespace {

const std::string kSource = SOURCE_DIR;
const std::string kShearsim = SHEARSIM_BIN;
const std::string kPaper = kSource + "/simulator/scenes/paper.ini";
const std::string kTiny = kSource + "/simulator/scenes/tiny.ini";

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_path = fs::temp_directory_path() / ("shearsim-" + std::string(info->test_suite_name()) + "-" + info->name() +
                                          "-" + std::to_string(::getpid()));
    fs::remove_all(m_path);
    fs::create_directories(m_path / "cwd");
  }
  ~TempDir() { fs::remove_all(m_path); }
  fs::path cwd() const { return m_path / "cwd"; }  // where the commands run; holds nothing else
  std::string file(const std::string& name) const { return (m_path / name).string(); }

 private:
  fs::path m_path;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Result {
  int rc = -1;
  std::string out, err;
};

// Runs shearsim with args in dir.cwd(), stdout and stderr captured outside it.
Result shearsim(const std::string& args, const TempDir& dir) {
  const std::string cmd = "cd '" + dir.cwd().string() + "' && '" + kShearsim + "' " + args + " >" +
                          dir.file("out.txt") + " 2>" + dir.file("err.txt");
  const int status = std::system(cmd.c_str());
  Result r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir.file("out.txt"));
  r.err = slurp(dir.file("err.txt"));
  return r;
}

// The "key = value" lines of one [section] of a dry-run text (comments after "#" dropped).
std::map<std::string, std::string> section_of(const std::string& text, const std::string& section) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] == '[') {
      inside = line == "[" + section + "]";
      continue;
    }
    if (!inside || line.empty() || line[0] == '#') continue;
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    std::string value = line.substr(eq + 3);
    const auto hash = value.find("  #");
    if (hash != std::string::npos) value = value.substr(0, hash);
    out[line.substr(0, eq)] = value;
  }
  return out;
}

double num(const std::map<std::string, std::string>& m, const std::string& key) {
  const auto it = m.find(key);
  if (it == m.end()) {
    ADD_FAILURE() << "no line '" << key << " = ...'";
    return std::nan("");
  }
  return std::stod(it->second);
}

Cli cli_of(std::vector<std::string> args) {
  args.insert(args.begin(), "shearsim");
  return testrun::command_line(args);
}

fs::path scratch(const std::string& name) { return testrun::scratch_in("shearsim_dry_test_", name); }

Cli tiny_cli(const std::string& name, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"--config", kTiny, "--output.file=" + scratch(name + ".h5").string(),
                                   "--output.checkpoint=" + scratch(name + ".ckpt.h5").string()};
  for (auto& e : extra) args.push_back("--" + e);
  return cli_of(args);
}

void remove_run(const std::string& name) {
  fs::remove(scratch(name + ".h5"));
  fs::remove(scratch(name + ".ckpt.h5"));
  std::error_code ec;
  fs::remove(scratch(name).parent_path(), ec);  // once empty
}

std::string without_line(const std::string& text, const std::string& line) {
  const auto at = text.find(line + "\n");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no line '" << line << "' in\n" << text;
    return text;
  }
  return text.substr(0, at) + text.substr(at + line.size() + 1);
}

}  // namespace

// ---------------------------------------------------------------------------------------
// --dry-run

TEST(DryRun, PaperSceneFromTheCommandLinePrintsTheDerivedValuesAndWritesNothing) {
  TempDir dir;
  const Result r = shearsim("--config " + kPaper + " --dry-run", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  // Nothing written: no record, no checkpoint, nothing at all in the working directory.
  EXPECT_FALSE(fs::exists(dir.cwd() / "paper.h5"));
  EXPECT_FALSE(fs::exists(dir.cwd() / "paper.h5.ckpt.h5"));
  EXPECT_TRUE(fs::is_empty(dir.cwd()));
  std::printf("paper.ini --dry-run:\n%s", r.out.substr(r.out.find("# derived")).c_str());

  // The resolved options come first.
  const auto scene = section_of(r.out, "scene");
  EXPECT_EQ(scene.count("phi") ? scene.at("phi") : "", "0.671");
  EXPECT_EQ(scene.count("phi_convention") ? scene.at("phi_convention") : "", "paper");
  const auto d = section_of(r.out, "derived");
  const double z0 = num(d, "z0");
  EXPECT_NEAR(z0, 0.15997, 5e-6);
  EXPECT_NEAR(num(d, "z0_over_d"), z0 / 0.01, 1e-9);
  EXPECT_NEAR(num(d, "phi"), 0.671, 1e-12);  // the paper convention: what scene.phi says
  EXPECT_NEAR(num(d, "phi_mobile"), 0.6383, 5e-4);
  EXPECT_LT(num(d, "phi_mobile"), num(d, "phi"));
  EXPECT_EQ(num(d, "n_mobile"), 576 + 1091);
  EXPECT_GT(num(d, "n_wall"), 0);
  // gdot = U / Z0; Sl = d gdot / Vc with alpha = 1 and Sl = 0.01
  EXPECT_NEAR(num(d, "shear_rate"), 0.001 / z0, 1e-12);
  EXPECT_NEAR(num(d, "v_c"), 0.01 * (0.001 / z0) / 0.01, 1e-12);
  const double dt_limit = num(d, "dt_limit");
  EXPECT_GT(dt_limit, 5e-5);  // the scene's dt_prepare = 5e-5 s is accepted
  EXPECT_LT(dt_limit, 1e-2);
  EXPECT_NEAR(num(d, "dt_margin"), 5e-5 / dt_limit, 1e-9 * 5e-5 / dt_limit);
  // The shear to strain 30 at U = 1e-3 m/s and dt = 1e-5 s: 30 Z0 / (U dt) steps.
  const double steps = num(d, "steps_shear");
  EXPECT_NEAR(steps, 30 * z0 / (0.001 * 1e-5), 2.0);
  EXPECT_NEAR(num(d, "steps_relax"), 0.5 / 5e-5, 1.0);
  EXPECT_GT(num(d, "steps_compress"), 0);
  EXPECT_GT(num(d, "simulated_time"), 30 * z0 / 0.001);
}

// The defaults that --help shows are one valid scene: a dry run with no option but --dry-run
// passes validation, and giving every option explicitly at the value --help prints for it
// resolves to the same scene (the same resolved options and derived values).
TEST(DryRun, HelpDefaultsAreAValidSceneAndRunAsShown) {
  TempDir dir;
  const Result bare = shearsim("--dry-run", dir);
  ASSERT_EQ(bare.rc, 0) << bare.err;
  const Result help = shearsim("--help", dir);
  ASSERT_EQ(help.rc, 0) << help.err;
  std::istringstream in(help.out);
  std::string line, args;
  int n = 0;
  while (std::getline(in, line)) {
    // "  --section.key arg (=value)  description": a scene option and its default
    const auto dash = line.find("  --");
    const auto open = line.find(" arg (=");
    if (dash != 0 || open == std::string::npos || line.find('.') > open) continue;
    const auto close = line.find(')', open);
    ASSERT_NE(close, std::string::npos) << line;
    const std::string name = line.substr(2, open - 2), value = line.substr(open + 7, close - open - 7);
    args += " '" + name + "=" + value + "'";
    ++n;
  }
  EXPECT_GT(n, 40) << "options with defaults found in --help";
  const Result all = shearsim("--dry-run" + args, dir);
  ASSERT_EQ(all.rc, 0) << all.err;
  EXPECT_EQ(all.out, bare.out);
  EXPECT_TRUE(fs::is_empty(dir.cwd()));
}

TEST(DryRun, ZeroFollowsPhiAndItsConvention) {
  const double area = 0.12 * 0.08;
  // the paper convention at 0.671 (as on the command line above), at 0.622, and mobile at 0.671
  const Cli paper = cli_of({"--config", kPaper, "--dry-run"});
  const Cli low = cli_of({"--config", kPaper, "--dry-run", "--scene.phi=0.622"});
  const Cli mobile = cli_of({"--config", kPaper, "--dry-run", "--scene.phi_convention=mobile"});
  EXPECT_TRUE(paper.dry_run);
  const auto dp = section_of(dry_run_text(paper), "derived");
  const auto dl = section_of(dry_run_text(low), "derived");
  const auto dm = section_of(dry_run_text(mobile), "derived");
  EXPECT_NEAR(num(dp, "z0"), 0.15997, 5e-6);
  EXPECT_NEAR(num(dl, "z0"), 0.17257, 5e-6);
  EXPECT_NEAR(num(dl, "phi"), 0.622, 1e-12);
  EXPECT_NEAR(num(dm, "z0"), 0.15217, 5e-6);
  EXPECT_NEAR(num(dm, "phi_mobile"), 0.671, 1e-12);  // mobile: scene.phi counts mobile spheres only
  EXPECT_GT(num(dm, "phi"), 0.671);
  // Against the volumes: paper Z0 = (V_mobile + V_wall) / (X0 Y0 phi), mobile V_mobile / (X0 Y0 phi).
  const double vm = mobile_volume(paper.config), vw = wall_volume_inside(paper.config);
  EXPECT_NEAR(num(dp, "z0"), (vm + vw) / (area * 0.671), 1e-15);
  EXPECT_NEAR(num(dl, "z0"), (vm + vw) / (area * 0.622), 1e-15);
  EXPECT_NEAR(num(dm, "z0"), vm / (area * 0.671), 1e-15);
  EXPECT_NEAR(num(dp, "phi_mobile"), vm / (area * num(dp, "z0")), 1e-12);
  // the dry run and the parsed configuration agree
  EXPECT_DOUBLE_EQ(num(dp, "z0"), paper.config.z0);
  EXPECT_DOUBLE_EQ(num(dm, "z0"), mobile.config.z0);
  // the resolved options name the convention
  EXPECT_EQ(section_of(dry_run_text(mobile), "scene").at("phi_convention"), "mobile");
}

TEST(DryRun, BadConventionIsRefusedNamingTheOption) {
  TempDir dir;
  const Result r = shearsim("--config " + kPaper + " --dry-run --scene.phi_convention=foo", dir);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("scene.phi_convention"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("foo"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(fs::is_empty(dir.cwd()));
  try {
    cli_of({"--config", kPaper, "--scene.phi_convention=foo"});
    FAIL() << "phi_convention foo accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scene.phi_convention"), std::string::npos) << e.what();
  }
  // --dry-run takes a new run only
  const Result resume = shearsim("--resume x.ckpt.h5 --dry-run", dir);
  EXPECT_EQ(resume.rc, 2) << resume.err;
  EXPECT_NE(resume.err.find("--dry-run"), std::string::npos) << resume.err;
}

TEST(DryRun, ThreadAndWaitOptionsOutsideTheirRangeAreRefusedNamingThem) {
  for (const auto& [opt, value, range] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"run.threads", "0", "1 to 32"}, {"run.threads", "33", "1 to 32"}, {"run.spin_us", "-1", ">= 0"}}) {
    try {
      cli_of({"--config", kPaper, "--" + opt + "=" + value});
      FAIL() << opt << " = " << value << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(opt), std::string::npos) << m;
      EXPECT_NE(m.find(value), std::string::npos) << m;
      EXPECT_NE(m.find(range), std::string::npos) << m;
    }
  }
  EXPECT_NO_THROW(cli_of({"--config", kPaper, "--run.threads=32", "--run.spin_us=0"}));
}

// Found by fuzz/fuzz_ini: Boost.Program_options' message for a value or key that holds one of
// its own placeholders (%value%, %canonical_option%) never finished; now it is refused like
// any bad value, naming what was given.
TEST(DryRun, OptionTextHoldingAMessagePlaceholderIsRefusedNotAHang) {
  for (const auto& [arg, shown] : std::vector<std::pair<std::string, std::string>>{
           {"--scene.phi=%value%", "'%value%'"},
           {"--scene.x%canonical_option%=1", "scene.x%canonical_option%"},
           {"--run.threads=%option%", "'%option%'"}}) {
    try {
      cli_of({"--config", kPaper, arg});
      FAIL() << arg << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(shown), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(sim::parse_ini_text("[scene]\nphi = %value%\n", {}, nullptr), std::invalid_argument);
  EXPECT_THROW(sim::parse_ini_text("[co%canonical_option%k_n = 1\n", {}, nullptr), std::invalid_argument);
  EXPECT_THROW(sim::parse_ini_text("", {"scene.n_small=%value%"}, nullptr), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// checkpoints without scene.phi_convention

TEST(CheckpointConfig, TextWithoutPhiConventionIsReadAsMobile) {
  const Cli cli = tiny_cli("ckcfg");
  const std::string kept = cli.resolved_ini;
  ASSERT_NE(kept.find("phi_convention = paper\n"), std::string::npos) << kept;
  const std::string old = without_line(kept, "phi_convention = paper");
  ASSERT_EQ(old.find("phi_convention"), std::string::npos);
  const double area = 0.06 * 0.04;

  std::string ini;
  const Config c = checkpoint_config(old, {}, &ini);
  EXPECT_EQ(c.phi_convention, "mobile");
  EXPECT_DOUBLE_EQ(c.phi, 0.671);
  const double vm = mobile_volume(c), vw = wall_volume_inside(c);
  EXPECT_NEAR(c.z0, vm / (area * c.phi), 1e-15);
  EXPECT_NEAR(c.phi_mobile, 0.671, 1e-12);
  EXPECT_NE(ini.find("phi_convention = mobile"), std::string::npos) << ini;  // and so resumed again

  // With the line kept: the paper convention, the same Z0 as the run that wrote it.
  const Config k = checkpoint_config(kept, {}, nullptr);
  EXPECT_EQ(k.phi_convention, "paper");
  EXPECT_NEAR(k.z0, (vm + vw) / (area * 0.671), 1e-15);
  EXPECT_DOUBLE_EQ(k.z0, cli.config.z0);
  EXPECT_GT(k.z0, c.z0);

  // An override still wins over the default for old texts.
  const Config o = checkpoint_config(old, {"scene.phi_convention=paper"}, nullptr);
  EXPECT_EQ(o.phi_convention, "paper");
  EXPECT_DOUBLE_EQ(o.z0, k.z0);
  remove_run("ckcfg");
}

// ---------------------------------------------------------------------------------------
// the quasi-static counters at the end of a run

namespace {

struct Counts {
  std::size_t shear = 0, fast = 0;
};

Counts count_record(const std::string& path) {
  formats::RecordReader r(path);
  const auto stage = r.sample_stage();
  const auto inertia = r.observable("inertia_number");
  EXPECT_EQ(stage.size(), inertia.value.size());
  Counts c;
  for (std::size_t k = 0; k < stage.size(); ++k) {
    if (stage[k] != kStageShear) continue;
    ++c.shear;
    if (!(inertia.value[k] <= 1e-2)) ++c.fast;  // +inf (P <= 0) counts as fast
  }
  return c;
}

}  // namespace

TEST(QuasiStaticCount, RunSummaryCountsTheShearSamplesOfTheRecord) {
  const RunSummary s = run_simulation(tiny_cli("qs_slow", {"protocol.strain_target=0.03"}));
  const Counts c = count_record(scratch("qs_slow.h5").string());
  std::printf("tiny scene to strain 0.03: %zu shear samples, %zu with I > 1e-2; summary %.0f, %.0f\n", c.shear, c.fast,
              s.shear_samples, s.shear_samples_fast);
  ASSERT_GT(c.shear, 10u);
  EXPECT_EQ(s.shear_samples, static_cast<double>(c.shear));
  EXPECT_EQ(s.shear_samples_fast, static_cast<double>(c.fast));
  EXPECT_EQ(kQuasiStaticInertia, 1e-2);
  remove_run("qs_slow");
}

TEST(QuasiStaticCount, FastWallsGiveFastSamplesCountedAlike) {
  // Walls 38x faster: I is about 1e-2 (8e-3 at 0.3 m/s, all above at 0.42 m/s), so that part
  // of the shear samples is above the bound and part below.
  const RunSummary s = run_simulation(
      tiny_cli("qs_fast", {"protocol.strain_target=0.2", "protocol.wall_speed=0.38", "output.sample_every=5"}));
  const Counts c = count_record(scratch("qs_fast.h5").string());
  std::printf("tiny scene, wall speed 0.38 m/s: %zu shear samples, %zu with I > 1e-2; summary %.0f, %.0f\n", c.shear,
              c.fast, s.shear_samples, s.shear_samples_fast);
  ASSERT_GT(c.shear, 0u);
  EXPECT_GT(c.fast, 0u);
  EXPECT_LT(c.fast, c.shear);
  EXPECT_EQ(s.shear_samples, static_cast<double>(c.shear));
  EXPECT_EQ(s.shear_samples_fast, static_cast<double>(c.fast));
  remove_run("qs_fast");
}

TEST(QuasiStaticCount, ResumedRunCountsTheWholeRun) {
  // Cut late in the shear stage at a periodic checkpoint, resumed: the counters of
  // the resumed process cover the samples of both (fast walls as above, so that both
  // counters have something to count).
  const std::vector<std::string> opts = {"protocol.strain_target=0.2", "protocol.wall_speed=0.38",
                                         "output.sample_every=5", "output.checkpoint_every=300"};
  const RunSummary straight = run_simulation(tiny_cli("qs_straight", opts));
  RunHooks cut;
  cut.stop_after_segment = [](const RunState& rs) { return rs.segment == 1; };
  run_simulation(tiny_cli("qs_cut", opts), cut);
  const std::string ck = scratch("qs_cut.ckpt.h5").string();
  const std::int64_t cut1 = formats::read_checkpoint(ck).step;
  RunHooks mid;
  mid.stop_at_step = ((cut1 + 3 * straight.steps) / 4 / 300) * 300;  // a periodic checkpoint late in the shear
  ASSERT_GT(mid.stop_at_step, cut1);
  const RunSummary first = run_simulation(cli_of({"--resume", ck}), mid);
  const RunSummary s = run_simulation(cli_of({"--resume", ck}));
  const Counts c = count_record(scratch("qs_cut.h5").string());
  std::printf("tiny scene cut and resumed: %zu shear samples (%.0f before the cut), %zu fast; summary %.0f, %.0f\n",
              c.shear, first.shear_samples, c.fast, s.shear_samples, s.shear_samples_fast);
  ASSERT_GT(first.shear_samples, 0.0);
  ASSERT_LT(first.shear_samples, static_cast<double>(c.shear));
  EXPECT_GT(first.shear_samples_fast, 0.0);
  EXPECT_LT(first.shear_samples_fast, s.shear_samples_fast);
  EXPECT_EQ(s.shear_samples, static_cast<double>(c.shear));
  EXPECT_EQ(s.shear_samples_fast, static_cast<double>(c.fast));
  EXPECT_EQ(s.shear_samples, straight.shear_samples);
  EXPECT_EQ(s.shear_samples_fast, straight.shear_samples_fast);
  remove_run("qs_straight");
  remove_run("qs_cut");
}
