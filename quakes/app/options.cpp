#include "quakes/app/options.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "common/po_message.h"
#include "quakes/analysis/errors.h"

namespace po = boost::program_options;

namespace quakes {
namespace {

const char* kUsage =
    "usage: quakes <command> [options] RECORD...\n"
    "commands:\n"
    "  increments  dn_C, drho_EE over dt_q; C(drho_EE, dn_C); CDF of drho_EE/mean at 0 (JSON)\n"
    "  detect      quake events from jumps of n_C (CSV event table)\n"
    "  regime      regime label with the numbers that decided it (JSON)\n"
    "  spectrum    Welch PSDs of n_C, rho_EE and the wall shear stress (CSV)\n"
    "  stats       CCDFs, power-law fits, model comparison, b-value, threshold sweep (JSON)\n"
    "  catalog     HDF5 event catalog and its CSV twin\n"
    "  summary     one line per run; --json: one JSON object per run\n"
    "  diagram     runs grouped into state-diagram points (phi, model, Sl or mu0): seeds combined (CSV)\n"
    "  export      particles of events before and after (extended XYZ, LAMMPS dumps) for OVITO\n"
    "`quakes <command> --help` lists the options of a command.";

std::vector<double> parse_list(const std::string& text, const std::string& name) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0')
      throw InputError(name + " must be a comma-separated list of numbers (got '" + text + "')");
    v.push_back(x);
  }
  if (v.empty()) throw InputError(name + " must list at least one number (got '" + text + "')");
  return v;
}

// An option bound to x, with x's current value as its default, shown as the text that reads
// back exactly (param_text: exact_text for numbers, true/false for switches).
template <class T>
po::typed_value<T>* with_default(T& x, const std::string&) {
  return po::value(&x)->default_value(x, param_text(x));
}
// A list option: read as text, parsed into x by po::notify.
po::typed_value<std::string>* with_default(std::vector<double>& x, const std::string& name) {
  return po::value<std::string>()->default_value(param_text(x))->notifier(
      [&x, name](const std::string& text) { x = parse_list(text, name); });
}

// The options <section>.<key> of every field of params, bound to the fields and described by
// the parameters' own list (the text that the records and the catalog store), so that --help
// and the files say one thing.
template <class Params>
po::options_description param_options(const char* title, Params& params) {
  po::options_description d(title);
  Params::fields(params, [&](const char* key, auto& field, const char*, const char* description) {
    const std::string name = std::string(Params::kSection) + "." + key;
    d.add_options()(name.c_str(), with_default(field, name), description);
  });
  return d;
}

}  // namespace

namespace {
// A path as it will be opened: absolute, "." and ".." and the symbolic links of its existing
// part resolved (weakly_canonical alone leaves a relative path that does not exist relative).
std::string resolved_path(const std::string& p) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  if (ec) return p;
  const fs::path c = fs::weakly_canonical(abs, ec);
  return (ec ? abs.lexically_normal() : c).string();
}

// An output that is one of the input records would replace it, and two outputs that are one
// file would leave one of them half-written: refused before anything runs.
void refuse_outputs_over_inputs(const Options& o) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, std::string>> outs = {
      {"--output (-o)", o.output}, {"--series", o.series_out}, {"--cdf", o.cdf_out}, {"--csv", o.csv_out}};
  if (o.command == "catalog" && o.csv_out.empty() && !o.output.empty())
    outs.push_back({"--csv (by default --output with .csv)", fs::path(o.output).replace_extension(".csv").string()});
  for (std::size_t a = 0; a < outs.size(); ++a) {
    const auto& [name, out] = outs[a];
    if (out.empty()) continue;
    for (const std::string& in : o.inputs)
      if (resolved_path(out) == resolved_path(in))
        throw InputError("quakes " + o.command + ": " + name + " '" + out + "' is the input record '" + in +
                         "'; writing there would replace the record: choose another path");
    for (std::size_t b = a + 1; b < outs.size(); ++b)
      if (!outs[b].second.empty() && resolved_path(out) == resolved_path(outs[b].second))
        throw InputError("quakes " + o.command + ": " + name + " '" + out + "' and " + outs[b].first + " '" +
                         outs[b].second + "' are the same file: choose two paths");
  }
}
}  // namespace

namespace {

const std::vector<std::string> kCommands = {"increments", "detect", "regime",  "spectrum", "stats",
                                            "catalog",    "summary", "export", "diagram"};

// Which option groups and how many records a command takes.
struct CommandShape {
  bool inc, det, reg, steady, spec, stats, many_inputs;
  explicit CommandShape(const std::string& c)
      : inc(c != "spectrum"),
        det(c != "spectrum" && c != "increments"),
        reg(c == "regime" || c == "summary" || c == "diagram"),
        steady(c == "regime" || c == "summary" || c == "catalog" || c == "diagram"),
        spec(c == "spectrum"),
        stats(c == "stats"),
        many_inputs(c == "summary" || c == "diagram") {}
};

// --help, --output and the options one command has alone.
po::options_description general_options(Options& o) {
  const std::string& c = o.command;
  po::options_description general("general");
  general.add_options()("help,h", "this help")("output,o", po::value(&o.output),
                                                c == "catalog"   ? "HDF5 catalog to write (required)"
                                                : c == "export"  ? "directory to write (default: <record stem>_export)"
                                                : c == "diagram" ? "CSV file to write instead of stdout"
                                                                 : "file to write instead of stdout");
  if (c == "increments")
    general.add_options()("series", po::value(&o.series_out), "CSV of the increment series to write")(
        "cdf", po::value(&o.cdf_out), "CSV of the CDF of drho_EE/mean(rho_EE) to write");
  if (c == "catalog") general.add_options()("csv", po::value(&o.csv_out), "CSV twin (default: output with .csv)");
  if (c == "summary") general.add_options()("json", po::bool_switch(&o.json), "one JSON object per run");
  if (c == "diagram")
    general.add_options()("summaries", po::bool_switch(&o.from_summaries),
                          "the inputs are `quakes summary --json` files, not records (their analysis options apply)");
  if (c == "export")
    general.add_options()("event", po::value(&o.event), "the event to export (its index in `quakes detect`, from 0)")(
        "all", po::bool_switch(&o.all_events), "export every event that has snapshots on both sides");
  return general;
}

// Every option the command takes, in the order --help lists them.
po::options_description command_options(Options& o, const CommandShape& k) {
  po::options_description all("quakes " + o.command);
  all.add(general_options(o));
  if (k.inc) all.add(param_options("increments", o.inc));
  if (k.det) all.add(param_options("detect", o.det));
  if (k.reg) all.add(param_options("regime", o.reg));
  if (k.steady) all.add(param_options("steady state and quasi-static check", o.steady));
  if (k.spec) all.add(param_options("spectrum", o.spec));
  if (k.stats) all.add(param_options("stats", o.stats));
  return all;
}

// What the parser cannot check: the number of records, the outputs, --event and --all, ranges.
void check_options(const Options& o, const CommandShape& k, const po::variables_map& vm) {
  const std::string& c = o.command;
  if (o.inputs.empty()) throw InputError("quakes " + c + ": no input record given");
  if (!k.many_inputs && o.inputs.size() > 1)
    throw InputError("quakes " + c + " takes one record (got " + std::to_string(o.inputs.size()) + ")");
  if (c == "catalog" && o.output.empty()) throw InputError("quakes catalog: --output (-o) is required");
  refuse_outputs_over_inputs(o);
  if (c == "export") {
    const bool one = vm.count("event") > 0;
    if (one == o.all_events) throw InputError("quakes export: give exactly one of --event K and --all");
    if (one && o.event < 0) throw InputError("quakes export: --event must be >= 0 (got " + std::to_string(o.event) + ")");
  }
  o.inc.validate();
  o.det.validate();
  o.reg.validate();
  o.steady.validate();
  o.spec.validate();
  o.stats.validate();
}

}  // namespace

Options parse_command_line(int argc, char** argv) {
  Options o;
  if (argc < 2) throw InputError("no command given (see quakes --help)");
  o.command = argv[1];
  if (o.command == "--help" || o.command == "-h" || o.command == "help") {
    o.help = true;
    o.help_text = kUsage;
    return o;
  }
  if (std::find(kCommands.begin(), kCommands.end(), o.command) == kCommands.end())
    throw InputError("unknown command '" + o.command + "' (expected increments, detect, regime, spectrum, stats, "
                     "catalog, summary, export or diagram; see quakes --help)");
  const std::string& c = o.command;
  const CommandShape k(c);
  const po::options_description all = command_options(o, k);
  po::options_description hidden;
  hidden.add_options()("input", po::value(&o.inputs));
  po::options_description parse;
  parse.add(all).add(hidden);
  po::positional_options_description pos;
  pos.add("input", -1);

  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc - 1, argv + 1).options(parse).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error_with_option_name& e) {
    throw InputError(common::po_message(e) + " (see quakes " + c + " --help)");
  } catch (const po::error& e) {
    throw InputError(std::string(e.what()) + " (see quakes " + c + " --help)");
  }
  if (vm.count("help")) {
    std::ostringstream ss;
    ss << "usage: quakes " << c << " [options] RECORD" << (k.many_inputs ? "..." : "")
       << (c == "export" ? " (--event K | --all)" : "") << "\n" << all;
    o.help = true;
    o.help_text = ss.str();
    return o;
  }
  check_options(o, k, vm);
  return o;
}

}  // namespace quakes
