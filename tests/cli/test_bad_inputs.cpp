// A catalogue of bad inputs to both command-line tools, run as a user runs them: each must be
// refused with the exit code of the README's table (2 bad arguments, 3 file, 4 data or
// numerics), one line on stderr that starts with the tool's name and names what was wrong, no
// signal, and nothing written or changed in the folder it runs in (which holds every input).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Outcome {
  bool signalled = false;
  int code = -1;  // exit code, or the signal's number when signalled
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// Runs argv in dir, stdout and stderr to files outside it.
Outcome run_in(const fs::path& dir, const std::vector<std::string>& argv, const fs::path& logs) {
  const fs::path out = logs / "stdout", err = logs / "stderr";
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    if (!freopen(out.c_str(), "w", stdout) || !freopen(err.c_str(), "w", stderr)) _exit(127);
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  Outcome o;
  o.signalled = WIFSIGNALED(status);
  o.code = o.signalled ? WTERMSIG(status) : WEXITSTATUS(status);
  o.err = slurp(err);
  return o;
}

// Every file under dir with its size and modification time: what "nothing written" compares.
std::map<std::string, std::string> listing(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    struct stat st {};
    ::stat(e.path().c_str(), &st);
    m[fs::relative(e.path(), dir).string()] = std::to_string(st.st_size) + "@" + std::to_string(st.st_mtim.tv_sec) +
                                              "." + std::to_string(st.st_mtim.tv_nsec);
  }
  return m;
}

// A LAMMPS data file (atom_style sphere, SI) of two wall spheres per wall 3 d apart and the
// given mobile lines.
std::string lammps_data(const std::string& mobile_lines, int n_mobile, const std::string& wall_types = "3 4") {
  std::istringstream t(wall_types);
  int bottom = 0, top = 0;
  t >> bottom >> top;
  std::ostringstream s;
  s << "LAMMPS data file\n\n" << 4 + n_mobile << " atoms\n4 atom types\n0 0.02 xlo xhi\n0 0.01 ylo yhi\n"
    << "0 0.05 zlo zhi\n\nAtoms # sphere\n\n"
    << "1 " << bottom << " 0.01 1000 0.005 0.005 0\n2 " << bottom << " 0.01 1000 0.015 0.005 0\n"
    << "3 " << top << " 0.01 1000 0.005 0.005 0.03\n4 " << top << " 0.01 1000 0.015 0.005 0.03\n"
    << mobile_lines;
  return s.str();
}

struct Case {
  const char* name;
  const char* tool;  // "shearsim" or "quakes"
  std::vector<std::string> args;
  int code;          // the documented exit code
  const char* names; // what the one-line message must contain
};

// The catalogue: a table, one row a case.
const std::vector<Case> kCases = {
    // shearsim: arguments and the configuration file
    {"no_arguments", "shearsim", {}, 2, "no scene given"},
    {"positional_scene_file", "shearsim", {"tiny.ini"}, 2, "unexpected argument 'tiny.ini'"},
    {"config_missing", "shearsim", {"--config", "missing.ini"}, 2, "missing.ini"},
    {"config_directory", "shearsim", {"--config", "folder.ini"}, 2, "'folder.ini' is a directory"},
    {"config_empty", "shearsim", {"--config", "empty.ini"}, 2, "'empty.ini' holds no option"},
    {"config_comments_only", "shearsim", {"--config", "comments.ini"}, 2, "'comments.ini' holds no option"},
    {"config_invalid_line", "shearsim", {"--config", "junk.ini"}, 2, "junk.ini line 3"},
    {"config_duplicate_key", "shearsim", {"--config", "dup.ini"}, 2, "dup.ini line 3: contact.model is given again"},
    {"config_key_without_section", "shearsim", {"--config", "nosection.ini"}, 2, "did you mean scene.phi"},
    {"config_broken_section", "shearsim", {"--config", "badsection.ini"}, 2, "badsection.ini line 1"},
    {"config_bad_value", "shearsim", {"--config", "badvalue.ini"}, 2, "badvalue.ini line 2"},
    {"config_unknown_key", "shearsim", {"--config", "unknown.ini"}, 2, "unknown option 'contact.foo'"},
    // found by fuzz/fuzz_ini in the INI reader: Boost's message for this value never finished
    {"config_value_with_a_message_placeholder", "shearsim", {"--config", "placeholder.ini"}, 2,
     "placeholder.ini line 2"},
    {"unknown_option", "shearsim", {"--config", "tiny.ini", "--contact.foo=1"}, 2, "contact.foo"},
    // shearsim: values out of range
    {"phi_too_high", "shearsim", {"--config", "tiny.ini", "--scene.phi=1.2"}, 2, "scene.phi"},
    {"phi_not_a_number", "shearsim", {"--config", "tiny.ini", "--scene.phi=abc"}, 2, "scene.phi"},
    {"phi_nan", "shearsim", {"--config", "tiny.ini", "--scene.phi=nan"}, 2, "scene.phi"},
    {"phi_below_phi_init", "shearsim", {"--config", "tiny.ini", "--scene.phi=0.3"}, 2, "protocol.phi_init"},
    {"phi_init_too_high", "shearsim", {"--config", "tiny.ini", "--protocol.phi_init=0.5"}, 2, "protocol.phi_init"},
    {"model_unknown", "shearsim", {"--config", "tiny.ini", "--contact.model=hooke"}, 2, "contact.model"},
    {"mu0_negative", "shearsim", {"--config", "tiny.ini", "--contact.mu0=-1"}, 2, "contact.mu0"},
    {"slipperiness_negative", "shearsim", {"--config", "tiny.ini", "--contact.slipperiness=-1"}, 2,
     "contact.slipperiness"},
    {"dt_zero", "shearsim", {"--config", "tiny.ini", "--integration.dt=0"}, 2, "integration.dt"},
    {"dt_negative", "shearsim", {"--config", "tiny.ini", "--integration.dt=-1e-5"}, 2, "integration.dt"},
    {"dt_tiny_overflows_the_step_count", "shearsim", {"--config", "tiny.ini", "--integration.dt=1e-300"}, 2,
     "integration.dt"},
    {"dt_auto_without_sample_strain", "shearsim", {"--config", "tiny.ini", "--integration.dt=auto"}, 2,
     "output.sample_strain"},
    {"n_small_negative", "shearsim", {"--config", "tiny.ini", "--scene.n_small=-5"}, 2, "scene.n_small"},
    {"n_small_int64_max", "shearsim", {"--config", "tiny.ini", "--scene.n_small=9223372036854775807"}, 2,
     "scene.n_small"},
    {"seed_negative", "shearsim", {"--config", "tiny.ini", "--protocol.seed=-1"}, 2, "protocol.seed"},
    {"threads_zero", "shearsim", {"--config", "tiny.ini", "--run.threads=0"}, 2, "run.threads"},
    {"threads_huge", "shearsim", {"--config", "tiny.ini", "--run.threads=100000"}, 2, "run.threads"},
    {"overlap_ratio_zero", "shearsim", {"--config", "tiny.ini", "--limits.max_overlap_ratio=0"}, 2,
     "limits.max_overlap_ratio"},
    {"start_format_unknown", "shearsim", {"--config", "tiny.ini", "--start.format=pdb"}, 2, "start.format"},
    {"start_units_unknown", "shearsim", {"--config", "tiny.ini", "--start.units=imperial"}, 2, "start.units"},
    // shearsim: outputs over inputs, resume
    {"checkpoint_is_the_record", "shearsim",
     {"--config", "tiny.ini", "--output.file=out.h5", "--output.checkpoint=out.h5"}, 2, "output.checkpoint"},
    {"output_twice", "shearsim", {"--config", "tiny.ini", "--output", "a.h5", "--output.file=b.h5"}, 2, "--output"},
    {"record_over_start_file", "shearsim",
     {"--config", "tiny.ini", "--start.file=outside.data", "--output.file=outside.data"}, 2, "output.file"},
    // reproducers of issue 27: outputs named twice or over inputs, however spelled
    {"record_and_checkpoint_spelled_two_ways", "shearsim",
     {"--config", "tiny.ini", "--output.file=o1.h5", "--output.checkpoint=./o1.h5"}, 2, "are the same file"},
    {"record_is_the_held_file", "shearsim",
     {"--config", "tiny.ini", "--output.file=c3.held-a.h5", "--output.checkpoint=c3"}, 2, "held snapshots"},
    {"record_is_the_old_held_file", "shearsim",
     {"--config", "tiny.ini", "--output.file=c3.held.h5", "--output.checkpoint=c3"}, 2, "held snapshots"},
    {"record_over_its_config", "shearsim", {"--config", "tiny.ini", "--output.file=tiny.ini"}, 2, "the input --config"},
    {"record_is_the_checkpoint_temporary", "shearsim",
     {"--config", "tiny.ini", "--output.file=c8.tmp", "--output.checkpoint=c8"}, 2, "temporary"},
    {"record_is_the_checkpoints_lock", "shearsim",
     {"--config", "tiny.ini", "--output.file=c9.lock", "--output.checkpoint=c9"}, 2, "lock file"},
    {"config_endless", "shearsim", {"--config", "/dev/zero", "--dry-run"}, 2, "larger than 1 MiB"},
    {"dry_run_dt_past_the_limit", "shearsim", {"--config", "tiny.ini", "--dry-run", "--integration.dt=1e-3"}, 2,
     "stability limit"},
    {"resume_with_another_runs_record", "shearsim", {"--resume", "other.ckpt.h5"}, 3, "belongs to another run"},
    {"resume_damaged_checkpoint", "shearsim", {"--resume", "damaged.ckpt.h5"}, 3, "SHA-256"},
    {"dry_run_with_resume", "shearsim", {"--dry-run", "--resume", "ckpt.h5"}, 2, "--dry-run"},
    {"resume_with_config", "shearsim", {"--resume", "ckpt.h5", "--config", "tiny.ini"}, 2, "--resume takes no --config"},
    {"resume_changes_physics", "shearsim", {"--resume", "ckpt.h5", "--contact.mu0=0.2"}, 2, "contact.mu0"},
    {"resume_missing", "shearsim", {"--resume", "missing.ckpt.h5"}, 3, "missing.ckpt.h5"},
    {"resume_not_hdf5", "shearsim", {"--resume", "text.h5"}, 3, "text.h5"},
    {"resume_a_record", "shearsim", {"--resume", "record.h5"}, 3, "record.h5"},
    // shearsim: start files
    {"start_file_missing", "shearsim", {"--config", "tiny.ini", "--start.file=missing.data"}, 3, "missing.data"},
    {"start_file_endless", "shearsim", {"--config", "tiny.ini", "--start.file=/dev/zero", "--dry-run"}, 3,
     "longer than 1 MiB"},
    {"start_file_junk", "shearsim", {"--config", "tiny.ini", "--start.file=junk.data"}, 3, "junk.data"},
    {"start_file_sphere_outside_walls", "shearsim", {"--config", "tiny.ini", "--start.file=outside.data"}, 3,
     "outside the walls"},
    {"start_file_without_walls", "shearsim", {"--config", "tiny.ini", "--start.file=nowalls.data"}, 3,
     "both walls are needed"},
    {"start_file_extxyz_junk", "shearsim",
     {"--config", "tiny.ini", "--start.file=junk.xyz", "--start.format=extxyz"}, 3, "junk.xyz"},
    {"accuracy_without_from", "shearsim", {"accuracy", "--dt", "1e-5"}, 2, "--from"},
    {"accuracy_bad_dt", "shearsim", {"accuracy", "--from", "ckpt.h5", "--dt", "abc"}, 2, "--dt"},
    // quakes
    {"quakes_no_command", "quakes", {}, 2, "no command given"},
    {"quakes_unknown_command", "quakes", {"frobnicate", "record.h5"}, 2, "frobnicate"},
    {"quakes_no_record", "quakes", {"summary"}, 2, "no input record given"},
    {"quakes_record_missing", "quakes", {"summary", "missing.h5"}, 3, "missing.h5"},
    {"quakes_record_not_hdf5", "quakes", {"summary", "text.h5"}, 3, "text.h5"},
    {"quakes_record_truncated", "quakes", {"summary", "truncated.h5"}, 3, "truncated.h5"},
    {"quakes_checkpoint_is_not_a_record", "quakes", {"summary", "ckpt.h5"}, 3, "ckpt.h5"},
    {"quakes_unknown_option", "quakes", {"detect", "record.h5", "--detect.bogus=1"}, 2, "detect.bogus"},
    {"quakes_threshold_negative", "quakes", {"detect", "record.h5", "--detect.threshold=-1"}, 2, "detect.threshold"},
    {"quakes_dt_q_not_a_number", "quakes", {"increments", "record.h5", "--increments.dt_q=abc"}, 2, "increments.dt_q"},
    {"quakes_catalog_over_its_record", "quakes", {"catalog", "record.h5", "-o", "record.h5"}, 2, "record.h5"},
    {"quakes_csv_over_its_record", "quakes", {"catalog", "record.h5", "-o", "cat.h5", "--csv", "record.h5"}, 2,
     "record.h5"},
    {"quakes_csv_is_the_catalog", "quakes", {"catalog", "record.h5", "-o", "c2.h5", "--csv", "./c2.h5"}, 2,
     "are the same file"},
    {"quakes_no_shear_stage", "quakes", {"summary", "unsheared.h5"}, 4, "no shear-stage samples"},
    {"quakes_series_too_short", "quakes", {"increments", "record.h5", "--increments.dt_q=10"}, 4, "record.h5"},
    {"quakes_export_without_snapshots", "quakes", {"export", "record.h5", "--event", "0", "-o", "ovito"}, 4, "snapshot"},
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// The records and checkpoints the cases read: tests/cli/make_records.sh (the CTest fixture
// bad_inputs_records runs the same script).
void make_records(const fs::path& dir) {
  const std::string script = std::string(SOURCE_DIR) + "/tests/cli/make_records.sh";
  const std::string tiny = std::string(SOURCE_DIR) + "/simulator/scenes/tiny.ini";
  fs::create_directories(dir.parent_path());
  const Outcome r = run_in(dir.parent_path(), {"/bin/sh", script, SHEARSIM_BIN, tiny, dir.string()}, dir.parent_path());
  ASSERT_EQ(r.code, 0) << r.err;
}

class BadInputs : public ::testing::TestWithParam<Case> {
 protected:
  static fs::path root() { return fs::temp_directory_path() / ("shearsim_bad_inputs" + std::to_string(::getpid())); }
  static fs::path inputs() { return root() / "inputs"; }

  // The inputs every case reads, made once: scene files, start files, a checkpoint, records.
  static void SetUpTestSuite() {
    fs::remove_all(root());
    fs::create_directories(inputs());
    fs::create_directories(root() / "logs");
    const fs::path in = inputs();
    fs::copy_file(std::string(SOURCE_DIR) + "/simulator/scenes/tiny.ini", in / "tiny.ini");
    spit(in / "empty.ini", "");
    spit(in / "comments.ini", "# nothing but a comment\n\n");
    spit(in / "junk.ini", "[contact]\nmodel = ch\nthis is junk\n");
    spit(in / "dup.ini", "[contact]\nmodel = ch\nmodel = sh\n");
    spit(in / "nosection.ini", "phi = 0.6\n");
    spit(in / "badsection.ini", "[contact\nmodel = ch\n");
    spit(in / "badvalue.ini", "[contact]\nmu0 = abc\n");
    spit(in / "unknown.ini", "[contact]\nfoo = 1\n");
    spit(in / "placeholder.ini", "[scene]\nphi = %value%'\n");
    fs::create_directories(in / "folder.ini");
    spit(in / "text.h5", "this is not an HDF5 file\n");
    spit(in / "outside.data", lammps_data("5 1 0.009 1000 0.01 0.005 0.5\n", 1));
    spit(in / "nowalls.data", lammps_data("5 1 0.009 1000 0.01 0.005 0.015\n", 1, "1 2"));
    spit(in / "junk.data", "LAMMPS data file\n\nmany atoms\n");
    spit(in / "junk.xyz", "3\nnot a Lattice line\n");
    // A checkpoint and a record (without snapshots) of a short tiny run (strain 0.5: the
    // increments need that much), and a record that stops before the shear: made once by the
    // CTest fixture bad_inputs_records into RECORDS_DIR (or here, when run by hand), and
    // linked into this process's folder.
    const fs::path made = RECORDS_DIR;
    if (!fs::exists(made / "done")) make_records(made);
    for (const char* f : {"record.h5", "ckpt.h5", "unsheared.h5", "other.h5", "other.ckpt.h5", "damaged.ckpt.h5"}) {
      std::error_code ec;
      fs::create_hard_link(made / f, in / f, ec);
      if (ec) fs::copy_file(made / f, in / f);
    }
    const std::string whole = slurp(in / "record.h5");
    spit(in / "truncated.h5", whole.substr(0, whole.size() / 2));
  }
  static void TearDownTestSuite() { fs::remove_all(root()); }
};

TEST_P(BadInputs, RefusedWithTheDocumentedCodeOneNamedLineAndNothingWritten) {
  const Case& c = GetParam();
  std::vector<std::string> argv = {std::string(c.tool) == "shearsim" ? SHEARSIM_BIN : QUAKES_BIN};
  argv.insert(argv.end(), c.args.begin(), c.args.end());
  const auto before = listing(inputs());
  const Outcome o = run_in(inputs(), argv, root() / "logs");
  ASSERT_FALSE(o.signalled) << "killed by signal " << o.code << "; stderr: " << o.err;
  EXPECT_EQ(o.code, c.code) << "stderr: " << o.err;
  std::string line = o.err;
  if (!line.empty() && line.back() == '\n') line.pop_back();
  EXPECT_FALSE(line.empty());
  EXPECT_EQ(line.find('\n'), std::string::npos) << "more than one line on stderr:\n" << o.err;
  EXPECT_EQ(line.rfind(std::string(c.tool) + ": ", 0), 0u) << "does not start with the tool's name: " << line;
  EXPECT_NE(line.find(c.names), std::string::npos) << "does not name '" << c.names << "': " << line;
  EXPECT_EQ(listing(inputs()), before) << "the folder changed: something was written, changed or removed";
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputs, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.name); });

}  // namespace
