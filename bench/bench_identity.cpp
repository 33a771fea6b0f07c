// bench/bench_identity.cpp -- bench_paper's check that the record does not depend on the
// thread count: a fixed number of steps from the prepared state with each thread count, the
// final state and every step's tally compared bit for bit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_paper.h"

using namespace sim;

namespace bench {

namespace {

// One named array of a run's record, as doubles (integers are exact in a double).
struct Series {
  std::string name;
  int stride = 1;     // 3 for 3-vectors
  std::string index;  // what an element is: "sphere", "pair", "step"
  std::vector<double> values;
};
using Record = std::vector<Series>;

Series vec3_series(const std::string& name, const std::string& index, const std::vector<Vec3>& v) {
  Series s{name, 3, index, {}};
  if (!v.empty()) s.values.assign(v.front().data(), v.front().data() + 3 * v.size());
  return s;
}

template <class T>
Series plain_series(const std::string& name, const std::string& index, const std::vector<T>& v) {
  return Series{name, 1, index, std::vector<double>(v.begin(), v.end())};
}

// Every field of the step's tally (and the per-sphere stability margin it sets).
std::vector<std::pair<const char*, double>> tally_fields(const Engine& e) {
  const StepTally& t = e.tally;
  return {{"e_damping", t.e_damping},
          {"e_friction", t.e_friction},
          {"e_tangential", t.e_tangential},
          {"max_sqrt_dr", t.max_sqrt_dr},
          {"max_overlap_ratio", t.max_overlap_ratio},
          {"worst_i", static_cast<double>(t.worst_i)},
          {"worst_j", static_cast<double>(t.worst_j)},
          {"n_clamped", static_cast<double>(t.n_clamped)},
          {"n_contacts", static_cast<double>(t.n_contacts)},
          {"n_wall_contacts", static_cast<double>(t.n_wall_contacts)},
          {"n_sliding", static_cast<double>(t.n_sliding)},
          {"sum_e_n", t.sum_e_n},
          {"sum_e_t", t.sum_e_t},
          {"sum_mu", t.sum_mu},
          {"last_particle_margin", e.last_particle_margin}};
}

constexpr long kTallyEvery = 100;

// `steps` steps of `law` from the prepared state on nt threads, tallied every kTallyEvery-th:
// the final state, then every step's tally.
Record record_run(const formats::CheckpointData& ck, const Config& c, const std::string& law, int nt, long steps) {
  auto e = sheared_engine(ck, c, law, nt, Engine::Kernel::fast);
  Record tallies;
  for (long s = 0; s < steps; ++s) {
    e->step((s + 1) % kTallyEvery == 0, nullptr);
    const auto fields = tally_fields(*e);
    if (tallies.empty())
      for (const auto& [name, v] : fields) tallies.push_back(Series{std::string("tally.") + name, 1, "step", {}});
    for (std::size_t k = 0; k < fields.size(); ++k) tallies[k].values.push_back(fields[k].second);
  }
  const Particles& p = e->p;
  Record r = {vec3_series("x", "sphere", p.x),
              vec3_series("v", "sphere", p.v),
              vec3_series("w", "sphere", p.w),
              vec3_series("f", "sphere", p.f),
              vec3_series("t", "sphere", p.t),
              vec3_series("f_damp", "sphere", p.f_damp),
              vec3_series("f_tang", "sphere", p.f_tang),
              plain_series("list.m_begin", "sphere", e->list.m_begin),
              plain_series("list.m_j", "pair", e->list.m_j),
              vec3_series("list.m_xi", "pair", e->list.m_xi)};
  r.insert(r.end(), tallies.begin(), tallies.end());
  return r;
}

// Where series x of b first differs from a, by how much, and how many values differ; "" if nowhere.
std::string first_difference(const Series& x, const Series& y) {
  if (x.values.size() != y.values.size())
    return x.name + " has " + std::to_string(y.values.size()) + " values, not " + std::to_string(x.values.size());
  const std::size_t bytes = x.values.size() * sizeof(double);
  if (bytes == 0 || std::memcmp(x.values.data(), y.values.data(), bytes) == 0) return "";
  std::size_t first = x.values.size(), n_diff = 0;
  for (std::size_t i = 0; i < x.values.size(); ++i)
    if (std::memcmp(&x.values[i], &y.values[i], sizeof(double)) != 0) {
      first = std::min(first, i);
      ++n_diff;
    }
  const double u = x.values[first], w = y.values[first];
  const double diff = std::abs(u - w);
  const double scale = std::max(std::abs(u), std::abs(w));
  std::string where = x.name + ", " + x.index + " " + std::to_string(first / x.stride);
  if (x.stride == 3) where += std::string(" ") + "xyz"[first % 3];
  char s[256];
  std::snprintf(s, sizeof s, ": %.17g vs %.17g (difference %.3g, relative %.3g); %zu of %zu values differ", u, w, diff,
                scale > 0 ? diff / scale : 0.0, n_diff, x.values.size());
  return where + s;
}

// "identical", or the first difference of b from a and the names of the series that differ.
std::string compare_records(const Record& a, const Record& b) {
  std::string first, differ, same;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::string d = first_difference(a[k], b[k]);
    std::string& names = d.empty() ? same : differ;
    names += (names.empty() ? "" : ", ") + a[k].name;
    if (first.empty()) first = d;
  }
  if (first.empty()) return "identical";
  return "DIFFERENT at " + first + "\n      differ: " + differ + "\n      identical: " + (same.empty() ? "none" : same);
}

}  // namespace

void check_identity(const formats::CheckpointData& ck, const Config& c, std::vector<int> threads, long steps) {
  threads.push_back(3);
  std::sort(threads.begin(), threads.end());
  threads.erase(std::unique(threads.begin(), threads.end()), threads.end());
  std::printf(
      "\nrecord identity: %ld steps from the prepared state (tallied every %ldth), fast kernel, bit for bit\n"
      "(memcmp) against %d thread(s): x, v, w, f, t, f_damp, f_tang, neighbour list, tangential histories\n"
      "(list.m_xi) at the end, and every step's tally (e_damping, e_tangential, e_friction, sum_e_n, ...)\n",
      steps, kTallyEvery, threads.front());
  if (threads.size() < 2) {
    std::printf("  only %d thread(s) available: nothing to compare\n", threads.front());
    return;
  }
  for (const std::string& law : timed_cases()) {
    if (law == "ch+tally") continue;  // the tallied steps are in every run
    std::fprintf(stderr, "bench_paper: identity check, %s\n", law.c_str());
    const Record base = record_run(ck, c, law, threads.front(), steps);
    for (std::size_t k = 1; k < threads.size(); ++k)
      std::printf("  %-12s %d threads: %s\n", law.c_str(), threads[k],
                  compare_records(base, record_run(ck, c, law, threads[k], steps)).c_str());
  }
}

}  // namespace bench
