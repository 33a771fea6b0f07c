// quakes/io/event_export.h -- the particles of one quake event, before and after it, as
// files OVITO (and ASE, LAMMPS) read: SPEC section 5, "per-event particle displacements
// between the snapshot before and after (periodic-aware) for OVITO".
//
// Built from the two snapshots the catalog names for the event (catalog_export.h: the last
// with step <= step(t-), the first with step >= step(t+)) and the record header:
//   disp = r_after - r_before of the UNWRAPPED positions (formats/SCHEMA.md, "Snapshots"):
//          exact and periodic-aware by construction, a sphere that crossed the periodic
//          boundary moves by its true small distance, not by a box length;
//   pos  = the positions folded into [0, X0) x [0, Y0) (z as it is), for display;
//   nc   = touching neighbours of each sphere in a snapshot (the contact list, walls too).
// Both frames carry the same disp, so that arrows can be drawn on either.
//
// Files (formats cited where they are written, event_export.cpp):
//   extended XYZ, two frames (https://github.com/libAtoms/extxyz; what ase.io.read and OVITO
//     read): Lattice, Origin, pbc="T T F", Properties=id:I:1:species:S:1:sphere_type:I:1:
//     radius:R:1:pos:R:3:velo:R:3:disp:R:3:contacts_before:I:1:contacts_after:I:1; species
//     is the element with atomic number = type (H small, He large, Li bottom wall, Be top
//     wall), as simulator/start/extxyz.cpp writes it, because ASE accepts element symbols only;
//   LAMMPS text dump, two timesteps, each with ITEM: TIME (https://docs.lammps.org/dump.html):
//     ITEM: ATOMS id type radius x y z vx vy vz dx dy dz nc;
//   LAMMPS dump local, the same two timesteps, one row per contact, with the label BONDS
//     (dump_modify label) and column names OVITO maps to bond properties by itself
//     (https://www.ovito.org/manual/reference/file_formats/input/lammps_dump_local.html):
//     ITEM: BONDS index ParticleIdentifiers.A ParticleIdentifiers.B PeriodicImage.X
//     PeriodicImage.Y PeriodicImage.Z delta fn en.
// Units SI throughout (m, m/s, N, J, s). Numbers are the shortest text that reads back as
// the same double.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/catalog.h"
#include "formats/record.h"

namespace quakes {

// The event a set of frames shows, as the catalog lists it.
struct ExportEvent : formats::CatalogEvent {
  std::size_t index = 0;  // row of the catalog (and of `quakes detect`), from 0
};

// One snapshot of the event, ready to format.
struct ExportFrame {
  std::string label;  // "before" or "after"
  std::int64_t step = 0;
  double time = 0, strain = 0;
  std::vector<double> position;          // N*3, m: x, y folded into the box, z unchanged
  std::vector<double> velocity;          // N*3, m/s
  std::vector<std::int32_t> n_contacts;  // N: touching neighbours of each sphere
  // Contacts (M): ids (not indices) of the two spheres, the periodic image of B as seen
  // from A (OVITO's bond vector is pos(B) - pos(A) + image * box), overlap, force, energy.
  std::vector<std::int64_t> id_a, id_b;
  std::vector<std::array<std::int32_t, 3>> image;
  std::vector<double> delta, f_n, e_n;  // m, N, J
};

struct EventFrames {
  ExportEvent event;
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> type;  // 1 small, 2 large, 3 bottom wall, 4 top wall
  std::vector<double> radius;      // m
  double box_x = 0, box_y = 0;     // periodic spans (m)
  double zlo = 0, zhi = 0;         // z bounds holding every sphere of both frames (m)
  std::vector<double> displacement;  // N*3, m: after - before, unwrapped
  ExportFrame before, after;
};

// x folded into [0, L).
double fold_periodic(double x, double length);

// Throws formats::FormatError when a snapshot does not fit the header (array sizes, contact
// indices out of range) or the box spans are not positive; DataError when a type has no
// element symbol.
EventFrames build_event_frames(const formats::RecordHeader& header, const formats::Snapshot& before,
                               const formats::Snapshot& after, const ExportEvent& event);

std::string event_file_stem(std::size_t index);  // "event_0007"
std::string event_extxyz(const EventFrames& f);
std::string event_dump(const EventFrames& f);
std::string event_dump_local(const EventFrames& f);

// The event window (its id, from 0) that holds both snapshots around an event, or -1: the
// snapshots are periodic ones, lie in two windows, or one is missing. windows: the record's
// /particles/all/event_window per snapshot (RecordReader::snapshot_windows).
std::int64_t event_window(std::int64_t snapshot_before, std::int64_t snapshot_after,
                          const std::vector<std::int64_t>& windows);
// Why an event of a record with event windows is not held by one ("" when it is, or when its
// snapshots around it are both periodic ones, which show it at the periodic cadence).
std::string outside_windows_reason(std::int64_t snapshot_before, std::int64_t snapshot_after,
                                   const std::vector<std::int64_t>& windows);

// Why an event cannot be exported ("" when it can): the catalog's snapshot indices are -1.
std::string missing_snapshot_reason(std::int64_t snapshot_before, std::int64_t snapshot_after,
                                    std::int64_t step_minus, std::int64_t step_plus,
                                    const std::vector<std::int64_t>& snapshot_steps);

// README.txt of an export directory: what the files hold and how to open them in OVITO.
std::string export_readme();

}  // namespace quakes
