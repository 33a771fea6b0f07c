// formats/record_reader.cpp -- RecordReader: a record read against the schema table.
#include "formats/record.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <type_traits>
#include <utility>

#include "formats/h5.h"
#include "formats/parameters.h"
#include "formats/record_layout.h"

namespace formats {

using namespace detail;

// =======================================================================================
// Reader

struct RecordReader::Impl {
  OpenRecord rec;
  std::map<std::pair<std::string, std::string>, std::size_t> param_index;
};

RecordReader::RecordReader(const std::string& path) : m_impl(std::make_unique<Impl>()) {
  m_impl->rec = open_record(path);
  const auto& params = m_impl->rec.header.parameters;
  for (std::size_t k = 0; k < params.size(); ++k) m_impl->param_index[{params[k].section, params[k].key}] = k;
}

RecordReader::~RecordReader() = default;

const RecordHeader& RecordReader::header() const { return m_impl->rec.header; }

std::size_t RecordReader::n_samples() const { return m_impl->rec.counts.samples; }

Series RecordReader::observable(const std::string& name) const {
  const OpenRecord& r = m_impl->rec;
  std::size_t k = 0;
  while (k < kObsCount && name != kObservables[k].name) ++k;
  if (k == kObsCount) {
    std::string valid;
    for (const auto& o : kObservables) valid += (valid.empty() ? "" : ", ") + std::string(o.name);
    r.file.fail("unknown observable '" + name + "'; valid names: " + valid +
                " (the protocol stage is read with sample_stage())");
  }
  if (!r.obs[k].valid())
    r.file.fail("this record has no observable '" + name + "' (" + observable_path(k, "value") +
                "): it was written by a shearsim older than that observable");
  Series s;
  s.step = r.ds[kDsSampleStep].read_rows<std::int64_t>(0, r.counts.samples);
  s.time = r.ds[kDsSampleTime].read_rows<double>(0, r.counts.samples);
  s.value = r.obs[k].read_rows<double>(0, r.counts.samples);
  return s;
}

std::vector<std::int32_t> RecordReader::sample_stage() const {
  const OpenRecord& r = m_impl->rec;
  return r.ds[kDsStage].read_rows<std::int32_t>(0, r.counts.samples);
}

std::size_t RecordReader::n_snapshots() const { return m_impl->rec.counts.frames; }

std::vector<std::int64_t> RecordReader::snapshot_steps() const { return m_impl->rec.snap_step; }

std::vector<std::int64_t> RecordReader::snapshot_windows() const {
  const OpenRecord& r = m_impl->rec;
  if (!r.ds[kDsSnapWindow].valid()) return std::vector<std::int64_t>(r.counts.frames, -1);
  return r.ds[kDsSnapWindow].read_rows<std::int64_t>(0, r.counts.frames);
}

Snapshot RecordReader::snapshot(std::size_t k) const {
  const OpenRecord& r = m_impl->rec;
  if (k >= r.counts.frames)
    r.file.fail("snapshot index " + std::to_string(k) + " out of range: the file has " +
                std::to_string(r.counts.frames) + " snapshots");
  Snapshot s;
  s.step = r.snap_step[k];
  s.time = r.ds[kDsSnapTime].read_rows<double>(k, 1)[0];
  s.strain = r.ds[kDsSnapStrain].read_rows<double>(k, 1)[0];
  s.window = r.ds[kDsSnapWindow].valid() ? r.ds[kDsSnapWindow].read_rows<std::int64_t>(k, 1)[0] : -1;
  for_each_particle_field(s, [&](RecordDataset d, const char*, auto& v) {
    v = r.ds[d].read_rows<typename std::decay_t<decltype(v)>::value_type>(k, 1);
  });
  const hsize_t first = static_cast<hsize_t>(r.contact_offset[k]), m = static_cast<hsize_t>(r.contact_count[k]);
  for_each_contact_field(s, [&](RecordDataset d, const char*, auto& v) {
    v = r.ds[d].read_rows<typename std::decay_t<decltype(v)>::value_type>(first, m);
  });
  return s;
}

const Parameter& RecordReader::parameter(const std::string& section, const std::string& key) const {
  auto it = m_impl->param_index.find({section, key});
  if (it == m_impl->param_index.end()) {
    std::string sections;
    for (const auto& p : m_impl->rec.header.parameters)
      if (sections.find("[" + p.section + "]") == std::string::npos) sections += " [" + p.section + "]";
    m_impl->rec.file.fail("parameter [" + section + "] " + key + " not found; sections present:" +
                          (sections.empty() ? std::string(" none") : sections));
  }
  return m_impl->rec.header.parameters[it->second];
}

}  // namespace formats
