// tests/quakes/test_export.cpp -- `quakes export` (quakes/io/event_export.h): frames built
// from hand-made snapshots (the displacement is the unwrapped difference even where a sphere
// crossed the periodic boundary, contact counts and bond images right), the three file
// formats' layout, and the CLI on synthetic records: exit codes 2 and 4, skipped events
// listed, nothing left behind on failure.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "quakes/analysis/errors.h"
#include "quakes/io/event_export.h"
#include "quakes/io/output.h"
#include "synthetic.h"
#include "test_util.h"

using namespace testutil;

namespace {

constexpr double kX0 = 0.06, kY0 = 0.04;

formats::RecordHeader four_spheres() {
  formats::RecordHeader h;
  h.id = {11, 12, 13, 14};
  h.type = {1, 2, 3, 4};
  h.radius = {0.004, 0.005, 0.005, 0.005};
  h.n_mobile = 2;
  h.box_x = kX0;
  h.box_y = kY0;
  return h;
}

formats::Snapshot snap(std::int64_t step, std::vector<double> pos, std::vector<std::int64_t> ci,
                       std::vector<std::int64_t> cj) {
  formats::Snapshot s;
  s.step = step;
  s.time = 0.001 * static_cast<double>(step);
  s.strain = 1e-4 * static_cast<double>(step);
  s.position = std::move(pos);
  s.velocity.assign(s.position.size(), 0.0);
  for (std::size_t i = 0; i < s.velocity.size(); ++i) s.velocity[i] = 0.1 * static_cast<double>(i);
  s.spin.assign(s.position.size(), 0.0);
  s.ci = std::move(ci);
  s.cj = std::move(cj);
  const double delta[] = {1e-5, 2e-5, 3e-5}, f_n[] = {0.5, 1.0, 1.5}, e_n[] = {1e-7, 2e-7, 3e-7};
  for (std::size_t k = 0; k < s.ci.size(); ++k) {
    s.delta.push_back(delta[k]);
    s.f_n.push_back(f_n[k]);
    s.e_n.push_back(e_n[k]);
  }
  s.f_t.assign(3 * s.ci.size(), 0.0);
  s.xi.assign(3 * s.ci.size(), 0.0);
  s.sliding.assign(s.ci.size(), 0);
  return s;
}

// Sphere 0 crosses x = X0 during the event; sphere 1 sits two box lengths out (unwrapped)
// and crosses x = 0 backwards in y; 2 and 3 are wall spheres.
formats::Snapshot before_snapshot() {
  return snap(1000,
              {0.0595, 0.01, 0.02,              //
               0.1205, 0.0001, 0.021,           // folded x 0.0005: touches sphere 0 across x = X0
               0.03, 0.02, 0.0,                 //
               0.031, 0.02, 0.05},
              {0, 0}, {1, 2});
}
formats::Snapshot after_snapshot() {
  return snap(1400,
              {0.0603, 0.0101, 0.0202,          // folded x 0.0003
               0.1207, -0.0002, 0.0211,         // folded y 0.0398
               0.03, 0.02, 0.0,                 //
               0.0314, 0.02, 0.0501},
              {0, 1, 2}, {1, 3, 3});
}

quakes::ExportEvent an_event() {
  quakes::ExportEvent e;
  e.index = 7;
  e.type = 2;
  e.step_minus = 1100;
  e.step_plus = 1300;
  e.t_minus = 1.1;
  e.t_plus = 1.3;
  e.strain_minus = 0.11;
  e.strain_plus = 0.13;
  return e;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

std::vector<double> numbers_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<double> v;
  std::string w;
  while (in >> w) v.push_back(std::strtod(w.c_str(), nullptr));
  return v;
}

}  // namespace

TEST(Export, FoldPeriodicStaysInsideTheBox) {
  EXPECT_DOUBLE_EQ(quakes::fold_periodic(0.07, kX0), 0.07 - kX0);
  EXPECT_DOUBLE_EQ(quakes::fold_periodic(-0.01, kX0), kX0 - 0.01);
  EXPECT_DOUBLE_EQ(quakes::fold_periodic(0.13, kX0), 0.13 - 2 * kX0);
  EXPECT_EQ(quakes::fold_periodic(kX0, kX0), 0.0);
  for (double x : {-1e-20, -kX0, -3 * kX0 + 1e-18, 5 * kX0}) {
    const double f = quakes::fold_periodic(x, kX0);
    EXPECT_GE(f, 0.0) << x;
    EXPECT_LT(f, kX0) << x;
  }
}

TEST(Export, DisplacementIsTheUnwrappedDifferenceAcrossThePeriodicBoundary) {
  const formats::Snapshot b = before_snapshot(), a = after_snapshot();
  const quakes::EventFrames f = quakes::build_event_frames(four_spheres(), b, a, an_event());
  ASSERT_EQ(f.displacement.size(), 12u);
  for (std::size_t k = 0; k < 12; ++k) EXPECT_EQ(f.displacement[k], a.position[k] - b.position[k]) << k;
  // Sphere 0: the folded x jumps by almost a box length, the displacement is 0.8 mm.
  EXPECT_NEAR(f.before.position[0], 0.0595, 1e-15);
  EXPECT_NEAR(f.after.position[0], 0.0003, 1e-15);
  EXPECT_GT(std::fabs(f.after.position[0] - f.before.position[0]), 0.05);
  EXPECT_NEAR(f.displacement[0], 0.0008, 1e-15);
  // Sphere 1: unwrapped two boxes out in x, crossing y = 0 backwards.
  EXPECT_NEAR(f.before.position[3], 0.0005, 1e-15);
  EXPECT_NEAR(f.after.position[4], kY0 - 0.0002, 1e-15);
  EXPECT_NEAR(f.displacement[3], 0.0002, 1e-15);
  EXPECT_NEAR(f.displacement[4], -0.0003, 1e-15);
  for (const auto* fr : {&f.before, &f.after})
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_GE(fr->position[3 * i], 0.0);
      EXPECT_LT(fr->position[3 * i], kX0);
      EXPECT_GE(fr->position[3 * i + 1], 0.0);
      EXPECT_LT(fr->position[3 * i + 1], kY0);
    }
  // z bounds hold every sphere of both frames.
  EXPECT_DOUBLE_EQ(f.zlo, -0.005);
  EXPECT_DOUBLE_EQ(f.zhi, 0.0551);
  EXPECT_EQ(f.before.label, "before");
  EXPECT_EQ(f.after.step, 1400);
}

TEST(Export, ContactCountsIdsAndBondImages) {
  const quakes::EventFrames f = quakes::build_event_frames(four_spheres(), before_snapshot(), after_snapshot(), an_event());
  EXPECT_EQ(f.before.n_contacts, (std::vector<std::int32_t>{2, 1, 1, 0}));
  EXPECT_EQ(f.after.n_contacts, (std::vector<std::int32_t>{1, 2, 1, 2}));
  EXPECT_EQ(f.before.id_a, (std::vector<std::int64_t>{11, 11}));
  EXPECT_EQ(f.before.id_b, (std::vector<std::int64_t>{12, 13}));
  EXPECT_EQ(f.after.id_b, (std::vector<std::int64_t>{12, 14, 14}));
  // Pair (0, 1) before: folded x 0.0595 and 0.0005; B's image one box up in x brings it to
  // 1 mm from A, as OVITO draws a bond pos(B) - pos(A) + image * box.
  EXPECT_EQ(f.before.image[0], (std::array<std::int32_t, 3>{1, 0, 0}));
  EXPECT_EQ(f.before.image[1], (std::array<std::int32_t, 3>{0, 0, 0}));
  const double bx = f.before.position[3] - f.before.position[0] + f.before.image[0][0] * kX0;
  EXPECT_NEAR(bx, 0.001, 1e-15);
  // After: sphere 0 folded to x 0.0003, sphere 1 to 0.0007 but y 0.0398 against 0.0101:
  // B's image one box down in y is the touching one (unwrapped y -0.0002 against 0.0101).
  EXPECT_EQ(f.after.image[0], (std::array<std::int32_t, 3>{0, -1, 0}));
  const double by = f.after.position[4] - f.after.position[1] + f.after.image[0][1] * kY0;
  EXPECT_NEAR(by, -0.0103, 1e-15);
  EXPECT_EQ(f.after.delta, (std::vector<double>{1e-5, 2e-5, 3e-5}));
  EXPECT_EQ(f.after.e_n[2], 3e-7);
}

TEST(Export, RefusesSnapshotsThatDoNotFitTheHeader) {
  formats::Snapshot b = before_snapshot();
  b.position.pop_back();
  EXPECT_THROW(quakes::build_event_frames(four_spheres(), b, after_snapshot(), an_event()), formats::FormatError);
  formats::Snapshot a = after_snapshot();
  a.cj[1] = 4;
  EXPECT_THROW(quakes::build_event_frames(four_spheres(), before_snapshot(), a, an_event()), formats::FormatError);
  formats::RecordHeader h = four_spheres();
  h.type[2] = 99;
  EXPECT_THROW(quakes::build_event_frames(h, before_snapshot(), after_snapshot(), an_event()), quakes::DataError);
}

TEST(Export, ExtendedXyzHasTwoFramesWithTheKeysAndColumns) {
  const quakes::EventFrames f = quakes::build_event_frames(four_spheres(), before_snapshot(), after_snapshot(), an_event());
  const std::vector<std::string> l = lines_of(quakes::event_extxyz(f));
  ASSERT_EQ(l.size(), 12u);
  EXPECT_EQ(l[0], "4");
  EXPECT_EQ(l[6], "4");
  EXPECT_NE(l[1].find("Lattice=\"0.06 0 0 0 0.04 0 0 0 " + quakes::csv_number(f.zhi - f.zlo) + "\""),
            std::string::npos)
      << l[1];
  EXPECT_NE(l[1].find("Origin=\"0 0 -0.005\""), std::string::npos) << l[1];
  EXPECT_NE(l[1].find("pbc=\"T T F\""), std::string::npos);
  EXPECT_NE(l[1].find("Properties=id:I:1:species:S:1:sphere_type:I:1:radius:R:1:pos:R:3:velo:R:3:disp:R:3:"
                      "contacts_before:I:1:contacts_after:I:1"),
            std::string::npos);
  EXPECT_NE(l[1].find("frame=before step=1000 "), std::string::npos) << l[1];
  EXPECT_NE(l[7].find("frame=after step=1400 "), std::string::npos) << l[7];
  EXPECT_NE(l[7].find(" event=7 event_type=II "), std::string::npos) << l[7];
  // Sphere 0 of the after frame: id, species, type, radius, pos, velo, disp, counts.
  EXPECT_EQ(l[8].substr(0, 7), "11 H 1 ");
  const std::vector<double> v = numbers_of(l[8].substr(5));  // from the type on
  ASSERT_EQ(v.size(), 13u);
  EXPECT_EQ(v[2], f.after.position[0]);
  EXPECT_EQ(v[8], f.displacement[0]);
  EXPECT_EQ(v[11], 2);  // contacts_before of sphere 0
  EXPECT_EQ(v[12], 1);
  EXPECT_EQ(l[11].substr(0, 6), "14 Be ");
}

TEST(Export, LammpsDumpAndDumpLocalShareTimestepsAndBox) {
  const quakes::EventFrames f = quakes::build_event_frames(four_spheres(), before_snapshot(), after_snapshot(), an_event());
  const std::vector<std::string> d = lines_of(quakes::event_dump(f));
  ASSERT_EQ(d.size(), 2u * (11 + 4));
  EXPECT_EQ(d[0], "ITEM: TIME");
  EXPECT_EQ(d[2], "ITEM: TIMESTEP");
  EXPECT_EQ(d[3], "1000");
  EXPECT_EQ(d[6], "ITEM: BOX BOUNDS pp pp ff");
  EXPECT_EQ(d[7], "0 0.06");
  EXPECT_EQ(d[9], "-0.005 " + quakes::csv_number(f.zhi));
  EXPECT_EQ(d[10], "ITEM: ATOMS id type radius x y z vx vy vz dx dy dz nc");
  EXPECT_EQ(d[18], "1400");
  const std::vector<double> a0 = numbers_of(d[26]);
  ASSERT_EQ(a0.size(), 13u);
  EXPECT_EQ(a0[0], 11);
  EXPECT_EQ(a0[3], f.after.position[0]);
  EXPECT_EQ(a0[9], f.displacement[0]);
  EXPECT_EQ(a0[12], 1);  // nc of that frame

  const std::vector<std::string> c = lines_of(quakes::event_dump_local(f));
  ASSERT_EQ(c.size(), 9u + 2 + 9 + 3);
  EXPECT_EQ(c[1], "1000");
  EXPECT_EQ(c[2], "ITEM: NUMBER OF BONDS");
  EXPECT_EQ(c[3], "2");
  EXPECT_EQ(c[8], "ITEM: BONDS index ParticleIdentifiers.A ParticleIdentifiers.B PeriodicImage.X PeriodicImage.Y "
                  "PeriodicImage.Z delta fn en");
  EXPECT_EQ(c[9], "1 11 12 1 0 0 1e-05 0.5 1e-07");
  EXPECT_EQ(c[12], "1400");
  EXPECT_EQ(c[14], "3");
  EXPECT_EQ(c[22], "3 13 14 0 0 0 3e-05 1.5 3e-07");
}

TEST(Export, MissingSnapshotReasons) {
  EXPECT_EQ(quakes::missing_snapshot_reason(-1, -1, 10, 20, {}), "the record has no snapshots");
  EXPECT_NE(quakes::missing_snapshot_reason(-1, 0, 10, 20, {30}).find("no snapshot at or before step(t-) = 10"),
            std::string::npos);
  EXPECT_NE(quakes::missing_snapshot_reason(0, -1, 10, 20, {5}).find("the last is at step 5"), std::string::npos);
  EXPECT_EQ(quakes::missing_snapshot_reason(0, 1, 10, 20, {5, 25}), "");
}

// ---------------------------------------------------------------------------------------
// The CLI on synthetic records (3 spheres, no contacts).

namespace {

synth::SawtoothSpec export_sawtooth() {
  synth::SawtoothSpec s;
  s.n = 6000;
  s.down_share = 0.5;
  s.drift = 2e-4;
  s.rho_base = 20;
  s.rho_rise = 0.1;
  return s;
}

std::size_t files_in(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

}  // namespace

TEST(ExportCli, AllEventsWithSnapshotsGiveThreeFilesEachAndAManifest) {
  TempDir dir;
  const synth::Series s = synth::sawtooth(2, export_sawtooth());
  synth::write_record(dir.file("r.h5"), s);
  const auto r = run(kQuakes + " export " + dir.file("r.h5") + " --all -o " + dir.file("out"), dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const Json m = parse_json(testutil::read_file(dir.file("out/export.json")));
  const std::size_t n = static_cast<std::size_t>(m["n_events"].num);
  EXPECT_EQ(n, s.at.size());
  ASSERT_GE(n, 2u);
  EXPECT_EQ(m["n_exported"].num, n);
  EXPECT_EQ(m["skipped"].items.size(), 0u);
  EXPECT_EQ(files_in(dir.path() / "out"), 3 * n + 2);
  // Numbering and snapshots as in the catalog (`quakes detect` with the same options).
  const auto d = run(kQuakes + " detect " + dir.file("r.h5"), dir);
  ASSERT_EQ(d.rc, 0);
  std::vector<std::string> rows;
  for (const std::string& l : lines_of(d.out))
    if (!l.empty() && l[0] != '#' && l[0] != 'i') rows.push_back(l);
  ASSERT_EQ(rows.size(), n);
  for (std::size_t k = 0; k < n; ++k) {
    const Json& e = m["events"].items[k];
    EXPECT_EQ(e["index"].num, k);
    EXPECT_EQ(e["xyz"].str, quakes::event_file_stem(k) + ".xyz");
    const std::string tail = "," + std::to_string(static_cast<long long>(e["snapshot_before"].num)) + "," +
                             std::to_string(static_cast<long long>(e["snapshot_after"].num)) + "," +
                             std::to_string(static_cast<long long>(e["snapshot_step_before"].num)) + "," +
                             std::to_string(static_cast<long long>(e["snapshot_step_after"].num)) + ",-1";
    EXPECT_EQ(rows[k].substr(rows[k].size() - tail.size()), tail) << rows[k];
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / (quakes::event_file_stem(k) + ".contacts.dump")));
  }
  EXPECT_EQ(m["parameters"]["detect"]["threshold"].num, 5);
  EXPECT_NE(testutil::read_file(dir.file("out/README.txt")).find("Load trajectory"), std::string::npos);

  // One event, another threshold: the same numbering as detect with that option.
  const auto one = run(kQuakes + " export " + dir.file("r.h5") + " --event 1 --detect.threshold=6 -o " + dir.file("one"), dir);
  ASSERT_EQ(one.rc, 0) << one.err;
  EXPECT_EQ(files_in(dir.path() / "one"), 5u);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "one" / "event_0001.dump"));
}

TEST(ExportCli, EventsWithoutSnapshotsAreSkippedOrRefused) {
  TempDir dir;
  const synth::Series s = synth::sawtooth(2, export_sawtooth());
  // One snapshot, at the first shear sample: every event lacks the snapshot after it.
  synth::write_record(dir.file("r.h5"), s, 1000000);
  const auto all = run(kQuakes + " export " + dir.file("r.h5") + " --all -o " + dir.file("out"), dir);
  ASSERT_EQ(all.rc, 0) << all.err;
  EXPECT_EQ(std::count(all.err.begin(), all.err.end(), '\n'), 1) << all.err;
  EXPECT_NE(all.err.find("skipped " + std::to_string(s.at.size()) + " of " + std::to_string(s.at.size())),
            std::string::npos)
      << all.err;
  EXPECT_NE(all.err.find("event 0 (no snapshot at or after step(t+)"), std::string::npos) << all.err;
  const Json m = parse_json(testutil::read_file(dir.file("out/export.json")));
  EXPECT_EQ(m["n_exported"].num, 0);
  ASSERT_EQ(m["skipped"].items.size(), s.at.size());
  EXPECT_NE(m["skipped"].items[0]["reason"].str.find("the last is at step 500"), std::string::npos);
  EXPECT_EQ(files_in(dir.path() / "out"), 2u);  // export.json and README.txt

  const auto one = run(kQuakes + " export " + dir.file("r.h5") + " --event 0 -o " + dir.file("one"), dir);
  expect_one_line_error(one, 4, "event 0 cannot be exported: no snapshot at or after step(t+)");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "one"));
}

TEST(ExportCli, BadArgumentsAndOutOfRangeEventsLeaveNothing) {
  TempDir dir;
  synth::write_record(dir.file("r.h5"), synth::sawtooth(2, export_sawtooth()));
  const std::string base = kQuakes + " export " + dir.file("r.h5") + " -o " + dir.file("out");
  expect_one_line_error(run(base, dir), 2, "exactly one of --event K and --all");
  expect_one_line_error(run(base + " --all --event 0", dir), 2, "exactly one of --event K and --all");
  expect_one_line_error(run(base + " --event=abc", dir), 2, "event");
  expect_one_line_error(run(base + " --event=-2", dir), 2, "--event must be >= 0");
  expect_one_line_error(run(base + " --all --detect.threshold=-1", dir), 2, "detect.threshold");
  expect_one_line_error(run(kQuakes + " export --all", dir), 2, "no input record");
  expect_one_line_error(run(base + " --event 999", dir), 4, "event 999 out of range");
  expect_one_line_error(run(kQuakes + " export " + dir.file("missing.h5") + " --all -o " + dir.file("out"), dir), 3,
                        "missing.h5");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
  // An output path that is a file is a file error; the file is left as it was.
  { std::ofstream(dir.file("plain")) << "x"; }
  expect_one_line_error(run(kQuakes + " export " + dir.file("r.h5") + " --all -o " + dir.file("plain"), dir), 3,
                        "not a directory");
  EXPECT_EQ(testutil::read_file(dir.file("plain")), "x");
  const auto help = run(kQuakes + " export --help", dir);
  EXPECT_EQ(help.rc, 0);
  EXPECT_NE(help.out.find("--event"), std::string::npos);
  EXPECT_NE(help.out.find("detect.threshold"), std::string::npos);
}

TEST(ExportCli, DefaultDirectoryIsTheRecordStem) {
  TempDir dir;
  synth::write_record(dir.file("run7.h5"), synth::sawtooth(2, export_sawtooth()));
  const auto r = run("cd " + dir.path().string() + " && " + kQuakes + " export run7.h5 --event 0", dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "run7_export" / "event_0000.xyz"));
  EXPECT_NE(r.out.find("1 of"), std::string::npos) << r.out;
}
