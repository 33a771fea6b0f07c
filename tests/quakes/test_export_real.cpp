// tests/quakes/test_export_real.cpp -- `quakes export --all` on the real record of the tiny
// scene (CTest fixture quakes_tiny_record, snapshots every 2000 steps), its files read back by
// real readers: ASE's extended XYZ reader (Debian python3-ase) and LAMMPS's read_dump
// (Debian lammps, binary lmp), and the dump local by a parser here. Each is compared with
// what the C++ side computes from the record's snapshots. What the readers saw is printed.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "formats/record.h"
#include "quakes/io/event_export.h"
#include "test_util.h"

using namespace testutil;

namespace {


// The export of every event of the tiny record, made once for all tests here.
class ExportReal : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s_dir = std::filesystem::temp_directory_path() / ("quakes-export-real-" + std::to_string(::getpid()));
    std::filesystem::remove_all(s_dir);
    const std::string cmd = kQuakes + " export " + kRecord + " --all -o " + s_dir.string() + " >" +
                            (s_dir.string() + ".out") + " 2>&1";
    s_rc = std::system(cmd.c_str());
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(s_dir);
    std::filesystem::remove(s_dir.string() + ".out");
  }
  void SetUp() override {
    ASSERT_EQ(s_rc, 0) << testutil::read_file(s_dir.string() + ".out");
    m_manifest = parse_json(testutil::read_file((s_dir / "export.json").string()));
    ASSERT_GT(m_manifest["events"].items.size(), 0u) << "the tiny record has no exportable event";
  }
  // The frames of exported event e (manifest row), as the C++ side builds them.
  quakes::EventFrames frames_of(const Json& e) const {
    const formats::RecordReader r(kRecord);
    quakes::ExportEvent ev;
    ev.index = static_cast<std::size_t>(e["index"].num);
    ev.type = static_cast<std::int32_t>(e["type"].num);
    return quakes::build_event_frames(r.header(), r.snapshot(static_cast<std::size_t>(e["snapshot_before"].num)),
                                      r.snapshot(static_cast<std::size_t>(e["snapshot_after"].num)), ev);
  }
  std::string path(const std::string& name) const { return (s_dir / name).string(); }

  static inline std::filesystem::path s_dir;
  static inline int s_rc = -1;
  Json m_manifest;
};

bool have(const std::string& probe) { return std::system((probe + " >/dev/null 2>&1").c_str()) == 0; }

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  std::string x;
  while (in >> x) w.push_back(x);
  return w;
}

// A LAMMPS text dump (atoms or local) as frames: timestep, box, column names, rows of words.
struct DumpFrame {
  std::int64_t step = -1;
  std::vector<std::string> box;  // the three "lo hi" lines
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

std::vector<DumpFrame> parse_dump(const std::string& text) {
  std::vector<DumpFrame> frames;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line == "ITEM: TIMESTEP") {
      frames.emplace_back();
      std::getline(in, line);
      frames.back().step = std::stoll(line);
    } else if (line.rfind("ITEM: NUMBER OF ", 0) == 0) {
      std::getline(in, line);
      frames.back().rows.reserve(std::stoul(line));
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      for (int k = 0; k < 3; ++k) {
        std::getline(in, line);
        frames.back().box.push_back(line);
      }
    } else if (line.rfind("ITEM: ", 0) == 0 && line != "ITEM: TIME" && !frames.empty() &&
               frames.back().columns.empty() && !frames.back().box.empty()) {
      const std::vector<std::string> w = words(line);
      frames.back().columns.assign(w.begin() + 2, w.end());
    } else if (line == "ITEM: TIME") {
      std::getline(in, line);
    } else if (!frames.empty() && !frames.back().columns.empty()) {
      frames.back().rows.push_back(words(line));
    }
  }
  return frames;
}

std::size_t column(const DumpFrame& f, const std::string& name) {
  for (std::size_t k = 0; k < f.columns.size(); ++k)
    if (f.columns[k] == name) return k;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

double num(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

}  // namespace

TEST_F(ExportReal, ManifestMatchesTheCatalogSnapshots) {
  const formats::RecordReader r(kRecord);
  const std::vector<std::int64_t> steps = r.snapshot_steps();
  std::printf("export of the tiny record: %zu of %g events exported\n", m_manifest["events"].items.size(),
              m_manifest["n_events"].num);
  for (const Json& e : m_manifest["events"].items) {
    const auto b = static_cast<std::size_t>(e["snapshot_before"].num), a = static_cast<std::size_t>(e["snapshot_after"].num);
    // The last snapshot at or before t-, the first at or after t+.
    EXPECT_LE(steps[b], e["step_minus"].num);
    if (b + 1 < steps.size()) {
      EXPECT_GT(steps[b + 1], e["step_minus"].num);
    }
    EXPECT_GE(steps[a], e["step_plus"].num);
    if (a > 0) {
      EXPECT_LT(steps[a - 1], e["step_plus"].num);
    }
    EXPECT_EQ(e["snapshot_step_before"].num, steps[b]);
    EXPECT_EQ(e["snapshot_step_after"].num, steps[a]);
    std::printf("  event %g: type %s, steps %g..%g, snapshots %g..%g, %g -> %g contacts, max displacement %.3g m\n",
                e["index"].num, e["type_name"].str.c_str(), e["step_minus"].num, e["step_plus"].num,
                e["snapshot_step_before"].num, e["snapshot_step_after"].num, e["n_contacts_before"].num,
                e["n_contacts_after"].num, e["max_displacement"].num);
  }
}

TEST_F(ExportReal, AseReadsTheExtendedXyz) {
  if (!have("/usr/bin/python3 -c 'import ase'")) GTEST_SKIP() << "ASE (Debian python3-ase) is not installed";
  TempDir dir;
  const std::string script = dir.file("read.py");
  {
    std::ofstream(script) << R"(import json, sys
import ase.io
frames = ase.io.read(sys.argv[1], index=':', format='extxyz')
out = {'n_frames': len(frames), 'frames': []}
for a in frames:
    out['frames'].append({
        'n': len(a), 'frame': a.info['frame'], 'step': int(a.info['step']), 'event': int(a.info['event']),
        'event_type': a.info['event_type'], 'pbc': [bool(p) for p in a.pbc],
        'cell': [float(a.cell[k][k]) for k in range(3)],
        'symbols': sorted(set(a.get_chemical_symbols())),
        'pos0': [float(x) for x in a.positions[0]],
        'disp_sum': [float(x) for x in a.arrays['disp'].sum(axis=0)],
        'disp_last': [float(x) for x in a.arrays['disp'][-1]],
        'radius_sum': float(a.arrays['radius'].sum()),
        'type_sum': int(a.arrays['sphere_type'].sum()),
        'id_last': int(a.arrays['id'][-1]),
        'contacts_before_sum': int(a.arrays['contacts_before'].sum()),
        'contacts_after_sum': int(a.arrays['contacts_after'].sum())})
print(json.dumps(out))
)";
  }
  for (const Json& e : m_manifest["events"].items) {
    const auto r = run("/usr/bin/python3 " + script + " " + path(e["xyz"].str), dir);
    ASSERT_EQ(r.rc, 0) << r.err;
    const Json j = parse_json(r.out);
    const quakes::EventFrames f = frames_of(e);
    const std::size_t n = f.id.size();
    ASSERT_EQ(j["n_frames"].num, 2);
    double disp_sum[3] = {0, 0, 0};
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) disp_sum[c] += f.displacement[3 * i + c];
    double radius_sum = 0;
    for (double v : f.radius) radius_sum += v;
    long type_sum = 0, nc_before = 0, nc_after = 0;
    for (std::size_t i = 0; i < n; ++i) {
      type_sum += f.type[i];
      nc_before += f.before.n_contacts[i];
      nc_after += f.after.n_contacts[i];
    }
    for (int k = 0; k < 2; ++k) {
      const Json& fr = j["frames"].items[static_cast<std::size_t>(k)];
      const quakes::ExportFrame& ours = k == 0 ? f.before : f.after;
      EXPECT_EQ(fr["n"].num, n);
      EXPECT_EQ(fr["frame"].str, k == 0 ? "before" : "after");
      EXPECT_EQ(fr["step"].num, ours.step);
      EXPECT_EQ(fr["event"].num, e["index"].num);
      EXPECT_EQ(fr["event_type"].str, e["type_name"].str);
      EXPECT_TRUE(fr["pbc"].items[0].b && fr["pbc"].items[1].b && !fr["pbc"].items[2].b);
      EXPECT_EQ(fr["cell"].items[0].num, f.box_x);
      EXPECT_EQ(fr["cell"].items[1].num, f.box_y);
      EXPECT_NEAR(fr["cell"].items[2].num, f.zhi - f.zlo, 1e-15);
      ASSERT_EQ(fr["symbols"].items.size(), 4u);  // H He Li Be: small, large, both walls
      for (int c = 0; c < 3; ++c) {
        // Exact: the text is the shortest that reads back as the same double.
        EXPECT_EQ(fr["pos0"].items[static_cast<std::size_t>(c)].num, ours.position[static_cast<std::size_t>(c)]);
        EXPECT_NEAR(fr["disp_sum"].items[static_cast<std::size_t>(c)].num, disp_sum[c], 1e-12);
        EXPECT_EQ(fr["disp_last"].items[static_cast<std::size_t>(c)].num, f.displacement[3 * (n - 1) + static_cast<std::size_t>(c)]);
      }
      EXPECT_NEAR(fr["radius_sum"].num, radius_sum, 1e-12);
      EXPECT_EQ(fr["type_sum"].num, type_sum);
      EXPECT_EQ(fr["id_last"].num, f.id.back());
      // Each contact counts once for each of its two spheres.
      EXPECT_EQ(fr["contacts_before_sum"].num, nc_before);
      EXPECT_EQ(fr["contacts_after_sum"].num, nc_after);
      EXPECT_EQ(nc_before, 2 * static_cast<long>(f.before.id_a.size()));
      EXPECT_EQ(nc_after, 2 * static_cast<long>(f.after.id_a.size()));
    }
    const Json& f0 = j["frames"].items[0];
    std::printf("ASE read %s: %g frames of %g atoms, frame 0 step %g, pos[0] = (%.10g, %.10g, %.10g), "
                "sum disp = (%.6g, %.6g, %.6g) m\n",
                e["xyz"].str.c_str(), j["n_frames"].num, f0["n"].num, f0["step"].num, f0["pos0"].items[0].num,
                f0["pos0"].items[1].num, f0["pos0"].items[2].num, f0["disp_sum"].items[0].num,
                f0["disp_sum"].items[1].num, f0["disp_sum"].items[2].num);
  }
}

TEST_F(ExportReal, LammpsReadDumpReadsBothTimesteps) {
  if (!have("command -v lmp")) GTEST_SKIP() << "LAMMPS (Debian lammps, binary lmp) is not installed";
  const Json& e = m_manifest["events"].items[0];
  const quakes::EventFrames f = frames_of(e);
  for (int k = 0; k < 2; ++k) {
    const quakes::ExportFrame& ours = k == 0 ? f.before : f.after;
    TempDir dir;
    // The box given here is replaced by the dump's (box yes); atoms are added with the
    // dump's ids and types (add keep). This LAMMPS (29 Sep 2021) takes no type field.
    {
      std::ofstream(dir.file("in.lmp")) << "units si\natom_style sphere\nboundary p p f\n"
                                        << "region box block 0 1 0 1 -1 1\ncreate_box 4 box\n"
                                        << "read_dump " << path(e["dump"].str) << " " << ours.step
                                        << " x y z vx vy vz box yes add keep\n"
                                        << "write_dump all custom " << dir.file("out.dump")
                                        << " id type x y z vx vy vz modify sort id format float %.17g\n";
    }
    const auto r = run("cd " + dir.path().string() + " && lmp -in in.lmp -log none -echo none", dir);
    ASSERT_EQ(r.rc, 0) << r.out << r.err;
    EXPECT_NE(r.out.find(std::to_string(f.id.size()) + " atoms added"), std::string::npos) << r.out;
    const std::vector<DumpFrame> back = parse_dump(testutil::read_file(dir.file("out.dump")));
    ASSERT_EQ(back.size(), 1u);
    const DumpFrame& b = back[0];
    EXPECT_EQ(b.step, ours.step);
    ASSERT_EQ(b.rows.size(), f.id.size());
    EXPECT_EQ(num(words(b.box[0])[1]), f.box_x);
    EXPECT_EQ(num(words(b.box[1])[1]), f.box_y);
    EXPECT_EQ(num(words(b.box[2])[0]), f.zlo);
    EXPECT_EQ(num(words(b.box[2])[1]), f.zhi);
    std::map<std::int64_t, std::size_t> index_of;
    for (std::size_t i = 0; i < f.id.size(); ++i) index_of[f.id[i]] = i;
    double worst = 0;
    for (const auto& row : b.rows) {
      const std::int64_t id = std::stoll(row[column(b, "id")]);
      ASSERT_TRUE(index_of.count(id)) << id;
      const std::size_t i = index_of[id];
      EXPECT_EQ(std::stoi(row[column(b, "type")]), f.type[i]);
      for (int c = 0; c < 3; ++c) {
        const double x = num(row[column(b, std::string(1, "xyz"[c]))]);
        worst = std::max(worst, std::fabs(x - ours.position[3 * i + static_cast<std::size_t>(c)]));
        EXPECT_EQ(num(row[column(b, std::string("v") + "xyz"[c])]), ours.velocity[3 * i + static_cast<std::size_t>(c)]);
      }
    }
    EXPECT_EQ(worst, 0.0);  // folded positions inside the box: LAMMPS keeps them as read
    std::printf("LAMMPS read_dump of %s timestep %lld: %zu atoms, ids and types as written, largest position "
                "difference %g m\n",
                e["dump"].str.c_str(), static_cast<long long>(ours.step), b.rows.size(), worst);
  }
}

TEST_F(ExportReal, DumpLocalHoldsTheContactsOfTheSameFrames) {
  const formats::RecordReader rec(kRecord);
  const formats::RecordHeader& h = rec.header();
  const double k_n = std::stod(rec.parameter("contact", "k_n").value);
  for (const Json& e : m_manifest["events"].items) {
    const std::vector<DumpFrame> atoms = parse_dump(testutil::read_file(path(e["dump"].str)));
    const std::vector<DumpFrame> bonds = parse_dump(testutil::read_file(path(e["contacts_dump"].str)));
    ASSERT_EQ(atoms.size(), 2u);
    ASSERT_EQ(bonds.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      const DumpFrame& a = atoms[static_cast<std::size_t>(k)];
      const DumpFrame& b = bonds[static_cast<std::size_t>(k)];
      EXPECT_EQ(a.step, b.step);
      EXPECT_EQ(a.box, b.box);
      const formats::Snapshot s =
          rec.snapshot(static_cast<std::size_t>(e[k == 0 ? "snapshot_before" : "snapshot_after"].num));
      EXPECT_EQ(b.step, s.step);
      ASSERT_EQ(b.rows.size(), s.ci.size());
      std::map<std::int64_t, std::vector<double>> atom;  // id -> x y z radius nc
      for (const auto& row : a.rows)
        atom[std::stoll(row[column(a, "id")])] = {num(row[column(a, "x")]), num(row[column(a, "y")]),
                                                  num(row[column(a, "z")]), num(row[column(a, "radius")]),
                                                  num(row[column(a, "nc")])};
      std::map<std::int64_t, int> count;
      double worst_gap = 0, worst_kn = 0;
      const double span[3] = {num(words(a.box[0])[1]), num(words(a.box[1])[1]), 0};
      for (std::size_t m = 0; m < b.rows.size(); ++m) {
        const auto& row = b.rows[m];
        const std::int64_t ia = std::stoll(row[column(b, "ParticleIdentifiers.A")]);
        const std::int64_t ib = std::stoll(row[column(b, "ParticleIdentifiers.B")]);
        ASSERT_TRUE(atom.count(ia) && atom.count(ib)) << ia << " " << ib;
        EXPECT_EQ(ia, h.id[static_cast<std::size_t>(s.ci[m])]);
        EXPECT_EQ(ib, h.id[static_cast<std::size_t>(s.cj[m])]);
        ++count[ia];
        ++count[ib];
        const double delta = num(row[column(b, "delta")]), en = num(row[column(b, "en")]);
        EXPECT_EQ(delta, s.delta[m]);
        EXPECT_EQ(num(row[column(b, "fn")]), s.f_n[m]);
        EXPECT_EQ(en, s.e_n[m]);
        // The bond from A to B's image has the length of the contact: R_a + R_b - delta.
        const auto& pa = atom[ia];
        const auto& pb = atom[ib];
        double d2 = 0;
        const char* img_col[3] = {"PeriodicImage.X", "PeriodicImage.Y", "PeriodicImage.Z"};
        for (int c = 0; c < 3; ++c) {
          const double d = pb[static_cast<std::size_t>(c)] - pa[static_cast<std::size_t>(c)] +
                           num(row[column(b, img_col[c])]) * span[c];
          d2 += d * d;
        }
        worst_gap = std::max(worst_gap, std::fabs(std::sqrt(d2) - (pa[3] + pb[3] - delta)));
        // E_N = sqrt(R_ij) K_N delta^2.5 / 2.5 with the record's K_N.
        const double r_ij = 1.0 / (1.0 / pa[3] + 1.0 / pb[3]);
        worst_kn = std::max(worst_kn, std::fabs(2.5 * en / (std::sqrt(r_ij) * std::pow(delta, 2.5)) / k_n - 1.0));
      }
      EXPECT_LT(worst_gap, 1e-12);
      EXPECT_LT(worst_kn, 1e-9);
      for (const auto& [id, p] : atom) EXPECT_EQ(p[4], count.count(id) ? count[id] : 0) << "nc of id " << id;
      if (e["index"].num == m_manifest["events"].items[0]["index"].num)
        std::printf("dump local %s timestep %lld: %zu contacts, ids in the dump, |bond| - (R_a + R_b - delta) <= %g m, "
                    "E_N / (sqrt(R_ij) K_N delta^2.5 / 2.5) - 1 <= %g\n",
                    e["contacts_dump"].str.c_str(), static_cast<long long>(b.step), b.rows.size(), worst_gap, worst_kn);
    }
  }
}
