#include "quakes/io/event_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "quakes/analysis/errors.h"
#include "quakes/io/output.h"

namespace quakes {

namespace {

// Element symbols by atomic number: ASE's extended XYZ reader takes species as element
// symbols only, so a sphere type t is written as the element with atomic number t.
const char* const kElements[] = {"", "H", "He", "Li", "Be", "B", "C", "N", "O", "F", "Ne"};
constexpr std::int32_t kMaxType = static_cast<std::int32_t>(std::size(kElements)) - 1;

const char* event_type_name(std::int32_t type) { return type == 1 ? "I" : type == 2 ? "II" : "unknown"; }

ExportFrame make_frame(const char* label, const formats::Snapshot& s, const formats::RecordHeader& h) {
  const std::size_t n = h.id.size();
  ExportFrame f;
  f.label = label;
  f.step = s.step;
  f.time = s.time;
  f.strain = s.strain;
  f.position.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    f.position[3 * i] = fold_periodic(s.position[3 * i], h.box_x);
    f.position[3 * i + 1] = fold_periodic(s.position[3 * i + 1], h.box_y);
    f.position[3 * i + 2] = s.position[3 * i + 2];
  }
  f.velocity = s.velocity;
  f.n_contacts.assign(n, 0);
  const std::size_t m = s.ci.size();
  for (std::size_t k = 0; k < m; ++k) {
    const auto a = static_cast<std::size_t>(s.ci[k]), b = static_cast<std::size_t>(s.cj[k]);
    ++f.n_contacts[a];
    ++f.n_contacts[b];
    f.id_a.push_back(h.id[a]);
    f.id_b.push_back(h.id[b]);
    // Folded positions of a touching pair can lie on opposite sides of the box; the image
    // that brings B next to A is the one of the minimum-image separation (spheres are far
    // smaller than the box, so it is unique). z is not periodic.
    std::array<std::int32_t, 3> img{0, 0, 0};
    const double span[2] = {h.box_x, h.box_y};
    for (int c = 0; c < 2; ++c) {
      const double d = f.position[3 * b + c] - f.position[3 * a + c];
      img[c] = -static_cast<std::int32_t>(std::lround(d / span[c]));
    }
    f.image.push_back(img);
    f.delta.push_back(s.delta[k]);
    f.f_n.push_back(s.f_n[k]);
    f.e_n.push_back(s.e_n[k]);
  }
  return f;
}

void check_snapshot(const formats::Snapshot& s, std::size_t n, const char* which) {
  const std::string what = std::string("snapshot ") + which + " the event (step " + std::to_string(s.step) + ")";
  if (s.position.size() != 3 * n || s.velocity.size() != 3 * n)
    throw formats::FormatError(what + " holds " + std::to_string(s.position.size() / 3) + " positions and " +
                               std::to_string(s.velocity.size() / 3) + " velocities; the header lists " +
                               std::to_string(n) + " spheres");
  const std::size_t m = s.ci.size();
  if (s.cj.size() != m || s.delta.size() != m || s.f_n.size() != m || s.e_n.size() != m)
    throw formats::FormatError(what + ": contact arrays of different lengths");
  for (std::size_t k = 0; k < m; ++k)
    if (s.ci[k] < 0 || s.cj[k] < 0 || static_cast<std::size_t>(s.ci[k]) >= n || static_cast<std::size_t>(s.cj[k]) >= n)
      throw formats::FormatError(what + ": contact " + std::to_string(k) + " indexes sphere " +
                                 std::to_string(s.ci[k]) + "/" + std::to_string(s.cj[k]) + " of " + std::to_string(n));
}

void put(std::string& s, double v) {
  s += ' ';
  s += csv_number(v);
}

void put(std::string& s, std::int64_t v) {
  s += ' ';
  s += std::to_string(v);
}

// The three "lo hi" lines of ITEM: BOX BOUNDS, shared by both dump files.
std::string box_bounds(const EventFrames& f) {
  return "ITEM: BOX BOUNDS pp pp ff\n0 " + csv_number(f.box_x) + "\n0 " + csv_number(f.box_y) + "\n" +
         csv_number(f.zlo) + " " + csv_number(f.zhi) + "\n";
}

}  // namespace

double fold_periodic(double x, double length) {
  double r = x - length * std::floor(x / length);
  // x just below a multiple of L rounds to r == L; the image at 0 is the same point.
  if (r >= length) r -= length;
  if (r < 0) r = 0;
  return r;
}

EventFrames build_event_frames(const formats::RecordHeader& h, const formats::Snapshot& before,
                               const formats::Snapshot& after, const ExportEvent& event) {
  const std::size_t n = h.id.size();
  if (h.type.size() != n || h.radius.size() != n)
    throw formats::FormatError("particle header: " + std::to_string(n) + " ids, " + std::to_string(h.type.size()) +
                               " types, " + std::to_string(h.radius.size()) + " radii");
  if (!(h.box_x > 0) || !(h.box_y > 0))
    throw formats::FormatError("box spans must be positive (got X0 = " + exact_text(h.box_x) +
                               ", Y0 = " + exact_text(h.box_y) + ")");
  check_snapshot(before, n, "before");
  check_snapshot(after, n, "after");
  for (std::size_t i = 0; i < n; ++i)
    if (h.type[i] < 1 || h.type[i] > kMaxType)
      throw DataError("sphere " + std::to_string(i) + " has type " + std::to_string(h.type[i]) +
                      ", which has no element symbol for the extended XYZ file (expected 1.." +
                      std::to_string(kMaxType) + ")");

  EventFrames f;
  f.event = event;
  f.id = h.id;
  f.type = h.type;
  f.radius = h.radius;
  f.box_x = h.box_x;
  f.box_y = h.box_y;
  f.displacement.resize(3 * n);
  for (std::size_t k = 0; k < 3 * n; ++k) f.displacement[k] = after.position[k] - before.position[k];
  f.before = make_frame("before", before, h);
  f.after = make_frame("after", after, h);
  // One box for both frames (the walls move a little in z): OVITO and LAMMPS then see the
  // same cell, and every sphere lies inside it as a non-periodic 'f' boundary requires.
  f.zlo = INFINITY;
  f.zhi = -INFINITY;
  for (const formats::Snapshot* s : {&before, &after})
    for (std::size_t i = 0; i < n; ++i) {
      f.zlo = std::min(f.zlo, s->position[3 * i + 2] - h.radius[i]);
      f.zhi = std::max(f.zhi, s->position[3 * i + 2] + h.radius[i]);
    }
  if (n == 0) f.zlo = f.zhi = 0;
  return f;
}

std::string event_file_stem(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "event_%04zu", index);
  return buf;
}

// Extended XYZ (https://github.com/libAtoms/extxyz): line 1 the number of atoms, line 2
// key=value pairs with Lattice (cell vectors, row by row), Properties (name:type:columns)
// and pbc; then one line per atom with the Properties columns in order.
std::string event_extxyz(const EventFrames& f) {
  const std::size_t n = f.id.size();
  const ExportEvent& e = f.event;
  std::string s;
  s.reserve(2 * (400 + n * 260));
  for (const ExportFrame* fr : {&f.before, &f.after}) {
    s += std::to_string(n) + "\n";
    s += "Lattice=\"" + csv_number(f.box_x) + " 0 0 0 " + csv_number(f.box_y) + " 0 0 0 " + csv_number(f.zhi - f.zlo) +
         "\" Origin=\"0 0 " + csv_number(f.zlo) + "\"";
    s += " Properties=id:I:1:species:S:1:sphere_type:I:1:radius:R:1:pos:R:3:velo:R:3:disp:R:3:"
         "contacts_before:I:1:contacts_after:I:1";
    s += " pbc=\"T T F\" units=si species_types=\"H:1 He:2 Li:3 Be:4\"";
    s += " frame=" + fr->label + " step=" + std::to_string(fr->step) + " time=" + csv_number(fr->time) +
         " strain=" + csv_number(fr->strain);
    s += " event=" + std::to_string(e.index) + " event_type=" + event_type_name(e.type) +
         " event_step_minus=" + std::to_string(e.step_minus) + " event_step_plus=" + std::to_string(e.step_plus) +
         " event_t_minus=" + csv_number(e.t_minus) + " event_t_plus=" + csv_number(e.t_plus) +
         " snapshot_step_before=" + std::to_string(f.before.step) +
         " snapshot_step_after=" + std::to_string(f.after.step) + "\n";
    for (std::size_t i = 0; i < n; ++i) {
      s += std::to_string(f.id[i]);
      s += ' ';
      s += kElements[f.type[i]];
      put(s, static_cast<std::int64_t>(f.type[i]));
      put(s, f.radius[i]);
      for (int c = 0; c < 3; ++c) put(s, fr->position[3 * i + c]);
      for (int c = 0; c < 3; ++c) put(s, fr->velocity[3 * i + c]);
      for (int c = 0; c < 3; ++c) put(s, f.displacement[3 * i + c]);
      put(s, static_cast<std::int64_t>(f.before.n_contacts[i]));
      put(s, static_cast<std::int64_t>(f.after.n_contacts[i]));
      s += '\n';
    }
  }
  return s;
}

// LAMMPS text dump, style custom (https://docs.lammps.org/dump.html): per timestep
// "ITEM: TIME" (what dump_modify time yes adds; OVITO reads it as the attribute Time),
// "ITEM: TIMESTEP", "ITEM: NUMBER OF ATOMS", "ITEM: BOX BOUNDS" with the boundary flags and
// one "lo hi" line per axis, then "ITEM: ATOMS" naming the columns.
std::string event_dump(const EventFrames& f) {
  const std::size_t n = f.id.size();
  std::string s;
  s.reserve(2 * (200 + n * 220));
  for (const ExportFrame* fr : {&f.before, &f.after}) {
    s += "ITEM: TIME\n" + csv_number(fr->time) + "\n";
    s += "ITEM: TIMESTEP\n" + std::to_string(fr->step) + "\n";
    s += "ITEM: NUMBER OF ATOMS\n" + std::to_string(n) + "\n";
    s += box_bounds(f);
    s += "ITEM: ATOMS id type radius x y z vx vy vz dx dy dz nc\n";
    for (std::size_t i = 0; i < n; ++i) {
      s += std::to_string(f.id[i]);
      put(s, static_cast<std::int64_t>(f.type[i]));
      put(s, f.radius[i]);
      for (int c = 0; c < 3; ++c) put(s, fr->position[3 * i + c]);
      for (int c = 0; c < 3; ++c) put(s, fr->velocity[3 * i + c]);
      for (int c = 0; c < 3; ++c) put(s, f.displacement[3 * i + c]);
      put(s, static_cast<std::int64_t>(fr->n_contacts[i]));
      s += '\n';
    }
  }
  return s;
}

// LAMMPS dump style local (https://docs.lammps.org/dump.html): "ITEM: NUMBER OF <label>",
// the box, "ITEM: <label>" naming the columns; LAMMPS's default label is ENTRIES, BONDS
// (dump_modify label) is the one that tells OVITO's reader the rows are bonds.
std::string event_dump_local(const EventFrames& f) {
  std::string s;
  for (const ExportFrame* fr : {&f.before, &f.after}) {
    const std::size_t m = fr->id_a.size();
    s += "ITEM: TIMESTEP\n" + std::to_string(fr->step) + "\n";
    s += "ITEM: NUMBER OF BONDS\n" + std::to_string(m) + "\n";
    s += box_bounds(f);
    s += "ITEM: BONDS index ParticleIdentifiers.A ParticleIdentifiers.B PeriodicImage.X PeriodicImage.Y "
         "PeriodicImage.Z delta fn en\n";
    for (std::size_t k = 0; k < m; ++k) {
      s += std::to_string(k + 1);
      put(s, fr->id_a[k]);
      put(s, fr->id_b[k]);
      for (int c = 0; c < 3; ++c) put(s, static_cast<std::int64_t>(fr->image[k][c]));
      put(s, fr->delta[k]);
      put(s, fr->f_n[k]);
      put(s, fr->e_n[k]);
      s += '\n';
    }
  }
  return s;
}

std::string missing_snapshot_reason(std::int64_t snapshot_before, std::int64_t snapshot_after,
                                    std::int64_t step_minus, std::int64_t step_plus,
                                    const std::vector<std::int64_t>& snapshot_steps) {
  if (snapshot_steps.empty()) return "the record has no snapshots";
  if (snapshot_before < 0)
    return "no snapshot at or before step(t-) = " + std::to_string(step_minus) + " (the first is at step " +
           std::to_string(snapshot_steps.front()) + ")";
  if (snapshot_after < 0)
    return "no snapshot at or after step(t+) = " + std::to_string(step_plus) + " (the last is at step " +
           std::to_string(snapshot_steps.back()) + ")";
  return "";
}

std::int64_t event_window(std::int64_t snapshot_before, std::int64_t snapshot_after,
                          const std::vector<std::int64_t>& windows) {
  if (snapshot_before < 0 || snapshot_after < 0) return -1;
  const auto b = static_cast<std::size_t>(snapshot_before), a = static_cast<std::size_t>(snapshot_after);
  if (a >= windows.size() || b >= windows.size()) return -1;
  return windows[b] >= 0 && windows[b] == windows[a] ? windows[b] : -1;
}

std::string outside_windows_reason(std::int64_t snapshot_before, std::int64_t snapshot_after,
                                   const std::vector<std::int64_t>& windows) {
  if (snapshot_before < 0 || snapshot_after < 0) return "";  // missing_snapshot_reason says why
  if (event_window(snapshot_before, snapshot_after, windows) >= 0) return "";
  const std::int64_t wb = windows.at(static_cast<std::size_t>(snapshot_before));
  const std::int64_t wa = windows.at(static_cast<std::size_t>(snapshot_after));
  if (wb < 0 && wa < 0) return "";
  auto where = [](std::int64_t w) { return w < 0 ? std::string("a periodic one") : "in window " + std::to_string(w); };
  return "no event window holds it: the snapshot before is " + where(wb) + ", the one after " + where(wa) +
         " (the online trigger did not fire on it, or its window ended before t+)";
}

std::string export_readme() {
  return R"(Particles of quake events, written by `quakes export` (see quakes/README.md).

Per event K (numbered from 0 as in `quakes detect` and the catalog), two frames: the
snapshot before the event (last with step <= step(t-)) and the one after (first with
step >= step(t+)); export.json lists the events, their times, strains and snapshot steps,
and the events skipped for want of a snapshot.

  event_KKKK.xyz            extended XYZ, 2 frames (ASE, OVITO)
  event_KKKK.dump           LAMMPS text dump, 2 timesteps:
                              id type radius x y z vx vy vz dx dy dz nc
  event_KKKK.contacts.dump  LAMMPS dump local of the contacts, the same 2 timesteps:
                              index ParticleIdentifiers.A ParticleIdentifiers.B
                              PeriodicImage.X PeriodicImage.Y PeriodicImage.Z delta fn en

Units are SI (m, m/s, N, J, s); the dumps carry no unit header. type: 1 small sphere,
2 large, 3 bottom wall, 4 top wall (species H, He, Li, Be in the .xyz). x and y are folded
into the periodic box [0, X0) x [0, Y0); dx dy dz (disp in the .xyz) is the displacement
over the event, after - before of the unwrapped positions, the same in both frames. nc is the
number of touching neighbours of a sphere in that frame (contacts_before, contacts_after in
the .xyz). delta is the overlap (m), fn the normal force (N, > 0 repulsive), en the normal
elastic energy E_N (J).

OVITO, contacts as bonds coloured by energy:
  1. File > Load File: event_KKKK.dump (two frames; id, type, radius, x y z map by
     themselves).
  2. Add modification > Load trajectory, and load event_KKKK.contacts.dump into it. The
     columns ParticleIdentifiers.A/.B (Bond Topology by particle identifier) and
     PeriodicImage.X/Y/Z map to bond properties by themselves; delta, fn, en become bond
     properties of those names.
  3. Add Color coding, operate on Bonds, input property en (E_N); bond width in the
     Bonds visual element.

OVITO, displacement arrows:
  Load event_KKKK.xyz (or the .dump with dx dy dz mapped to Displacement.X/Y/Z in the file
  source's column mapping) and, for the .xyz, map disp to Displacement if OVITO has not;
  the Vector display of Displacement draws the arrows. Colour coding on contacts_after minus
  contacts_before (Compute property) shows where contacts were made or broken.
)";
}

}  // namespace quakes
