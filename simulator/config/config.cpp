#include "simulator/config/config.h"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <cmath>
#include <numbers>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <variant>

#include <boost/program_options.hpp>

#include "simulator/contact/scenes.h"
#include "simulator/config/ini.h"
#include "simulator/config/option_table.h"
#include "simulator/core/state.h"
#include "simulator/core/text.h"

namespace po = boost::program_options;

namespace sim {

namespace {


// The shortest text that reads back as the same value (so the resolved INI re-runs exactly).
std::string to_text(const Target& t) {
  std::ostringstream s;
  std::visit(
      [&](auto* p) {
        using T = std::decay_t<decltype(*p)>;
        if constexpr (std::is_same_v<T, bool>) {
          s << (*p ? "true" : "false");
        } else if constexpr (std::is_same_v<T, double>) {
          s << exact(*p);
        } else {
          s << *p;
        }
      },
      t);
  return s.str();
}

po::options_description describe(std::vector<OptionSpec>& table) {
  po::options_description desc("Scene options (INI [section] key = value, or --section.key=value)");
  for (auto& o : table) {
    std::string h = std::string(o.help) + " [" + (o.unit[0] ? o.unit : "text") + "; " + o.range + "]";
    std::visit(
        [&](auto* p) {
          using T = std::decay_t<decltype(*p)>;
          if constexpr (std::is_same_v<T, bool>)
            desc.add_options()(o.name, po::value<bool>(p)->default_value(*p, *p ? "true" : "false"), h.c_str());
          else
            desc.add_options()(o.name, po::value<T>(p)->default_value(*p, to_text(o.target)), h.c_str());
        },
        o.target);
  }
  return desc;
}

std::string resolved_text(std::vector<OptionSpec>& table) {
  std::ostringstream s;
  std::string section;
  for (auto& o : table) {
    const std::string name = o.name;
    const auto dot = name.find('.');
    const std::string sec = name.substr(0, dot);
    if (sec != section) {
      s << (section.empty() ? "" : "\n") << "[" << sec << "]\n";
      section = sec;
    }
    s << name.substr(dot + 1) << " = " << to_text(o.target) << "\n";
  }
  return s.str();
}

void rethrow_po(const std::exception& e) { throw std::invalid_argument("bad option: " + po_message(e)); }

// Sl has a default (so that the defaults are a valid scene) and wins over v_c when both are set;
// a v_c that the user gave while leaving Sl at its default is what the user meant.
void explicit_v_c_wins(const po::variables_map& vm, Config& c) {
  if (vm.count("contact.v_c") && !vm["contact.v_c"].defaulted() && vm["contact.slipperiness"].defaulted())
    c.slipperiness = 0;
}

}  // namespace

Cli parse_command_line(int argc, const char* const* argv) {
  Cli cli;
  auto table = option_table(cli.config);
  po::options_description general("shearsim: sheared soft bidisperse spheres between walls of fixed spheres");
  std::string config_file;
  general.add_options()("help,h", "list every option with unit, default and allowed range")(
      "config", po::value<std::string>(&config_file), "INI file with the scene")(
      "resume", po::value<std::string>(&cli.resume), "continue the run saved in this checkpoint")(
      "output", po::value<std::string>(), "HDF5 record (same as --output.file)")(
      "dry-run", "validate, print the resolved options and derived quantities (Z0, phi, dt limit, steps per stage) "
                 "as key = value lines, and exit without running");
  po::options_description scene = describe(table);
  po::options_description all;
  all.add(general).add(scene);
  po::variables_map vm;
  try {
    if (argc <= 1)
      throw std::invalid_argument("no scene given: run shearsim --config FILE (simulator/scenes/ has examples), "
                                  "shearsim --resume CHECKPOINT, or shearsim --help");
    const po::parsed_options parsed = po::parse_command_line(argc, argv, all);
    for (const auto& o : parsed.options)
      if (o.position_key >= 0)
        throw std::invalid_argument("unexpected argument '" + o.value.front() +
                                    "': a scene file is given as --config FILE, a checkpoint as --resume FILE");
    po::store(parsed, vm);
    if (vm.count("help")) {
      std::ostringstream s;
      s << all;
      cli.help = true;
      cli.help_text = s.str();
      return cli;
    }
    if (vm.count("config")) {
      const std::string path = vm["config"].as<std::string>();
      const std::vector<IniEntry> entries = read_ini(read_config_file(path), path);
      if (entries.empty())
        throw std::invalid_argument("--config: '" + path + "' holds no option (empty, or comments only); "
                                    "simulator/scenes/ has complete scenes");
      store_ini(entries, scene, vm, path);
    }
    po::notify(vm);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    rethrow_po(e);
  }
  explicit_v_c_wins(vm, cli.config);
  cli.config_file = config_file;
  for (int a = 0; a < argc && cli.command.size() < 400; ++a) cli.command += (a ? " " : "") + std::string(argv[a]);
  bool output_file_given = false;  // on the command line (an INI's file = ... is overridden by --output)
  for (int a = 1; a < argc; ++a) output_file_given |= std::string(argv[a]).rfind("--output.file", 0) == 0;
  if (vm.count("output") && output_file_given)
    throw std::invalid_argument("--output and --output.file name the same thing; give one of them (got '" +
                                vm["output"].as<std::string>() + "' and '" + cli.config.output + "')");
  if (vm.count("output")) cli.config.output = vm["output"].as<std::string>();
  cli.dry_run = vm.count("dry-run") > 0;
  if (cli.dry_run && !cli.resume.empty()) throw std::invalid_argument("--dry-run takes a new run (--config), not --resume");
  if (!cli.resume.empty() && vm.count("config"))
    throw std::invalid_argument("--resume takes no --config (got '" + config_file +
                                "'): the checkpoint holds the run's configuration; change what may change with "
                                "--section.key=value");
  if (cli.resume.empty()) {
    validate(cli.config);
    cli.resolved_ini = resolved_text(table);
  } else {
    // Keep the raw command-line overrides; the checkpoint's stored configuration is the base.
    std::vector<std::string> overrides;
    for (int a = 1; a < argc; ++a) {
      const std::string arg = argv[a];
      if (arg.rfind("--", 0) == 0 && arg.find('.') != std::string::npos && arg.find('=') != std::string::npos)
        overrides.push_back(arg.substr(2));
    }
    if (vm.count("output")) overrides.push_back("output.file=" + vm["output"].as<std::string>());
    cli.resolved_ini.clear();
    for (auto& o : overrides) cli.resolved_ini += o + "\n";  // carried to main, which resolves
  }
  return cli;
}

Config parse_ini_text(const std::string& ini, const std::vector<std::string>& overrides, std::string* resolved,
                      const std::string& source) {
  Config c;
  auto table = option_table(c);
  po::options_description scene = describe(table);
  po::variables_map vm;
  try {
    std::vector<std::string> args;
    for (const auto& o : overrides) args.push_back("--" + o);
    po::store(po::command_line_parser(args).options(scene).run(), vm);
    store_ini(read_ini(ini, source), scene, vm, source);
    po::notify(vm);
    explicit_v_c_wins(vm, c);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    rethrow_po(e);
  }
  validate(c);
  if (resolved) *resolved = resolved_text(table);
  return c;
}

namespace {
constexpr double kPi = std::numbers::pi;
[[noreturn]] void bad(const std::string& option, const std::string& range, const std::string& got) {
  throw std::invalid_argument(option + " must be " + range + " (got " + got + ")");
}
void require(bool ok, const char* option, const char* range, double got) {
  if (!ok || !std::isfinite(got)) bad(option, range, num(got));
}
bool multiple_of(double x, double d) {
  const double q = x / d;
  return std::abs(q - std::round(q)) < 1e-9 * std::max(1.0, q) && std::round(q) >= 1;
}
}  // namespace

double mobile_volume(const Config& c) {
  return kPi / 6.0 * std::pow(c.d, 3) *
         (static_cast<double>(c.n_small) * kDiameterSmallCubed + static_cast<double>(c.n_large) * kDiameterLargeCubed);
}

double wall_volume_inside(const Config& c) {
  // Two square lattices of spacing d of spheres of diameter d; half of each lies between the
  // wall centre planes: 2 (X0 Y0 / d^2) (1/2) (pi/6) d^3 = X0 Y0 (pi/6) d.
  return c.box_x * c.box_y * kPi / 6.0 * c.d;
}

namespace {

// [scene] and [contact]: sizes, counts, the box lattice, phi, the law and its parameters.
void validate_scene_and_contact(Config& c) {
  require(c.d > 0, "scene.d", "> 0 m", c.d);
  require(c.mass > 0, "scene.mass", "> 0 kg", c.mass);
  constexpr std::int64_t kMaxSpheres = 100000000;  // far beyond any scene this code can run
  if (c.n_small < 0 || c.n_small > kMaxSpheres) bad("scene.n_small", "in [0, 100000000]", std::to_string(c.n_small));
  if (c.n_large < 0 || c.n_large > kMaxSpheres) bad("scene.n_large", "in [0, 100000000]", std::to_string(c.n_large));
  if (c.start_file.empty() && c.n_small + c.n_large < 1)
    bad("scene.n_small + scene.n_large", ">= 1", std::to_string(c.n_small + c.n_large));
  require(c.box_x > 0 && multiple_of(c.box_x, c.d), "scene.box_x", "a positive multiple of scene.d (square wall lattice)", c.box_x);
  require(c.box_y > 0 && multiple_of(c.box_y, c.d), "scene.box_y", "a positive multiple of scene.d (square wall lattice)", c.box_y);
  require(c.phi > 0 && c.phi < 0.9, "scene.phi", "in (0, 0.9)", c.phi);
  if (!contact::Laws::known(c.contact.model))
    bad("contact.model", "one of " + contact::Laws::names(), "'" + c.contact.model + "'");
  require(c.contact.k_n > 0, "contact.k_n", "> 0 Pa", c.contact.k_n);
  require(c.contact.k_t > 0, "contact.k_t", "> 0 Pa", c.contact.k_t);
  require(c.contact.tau >= 0, "contact.tau", ">= 0 s", c.contact.tau);
  if (contact::Laws::uses_mu0(c.contact.model)) require(c.contact.mu0 > 0, "contact.mu0", "> 0", c.contact.mu0);
  require(c.contact.alpha > 0, "contact.alpha", "> 0", c.contact.alpha);
  require(c.slipperiness >= 0, "contact.slipperiness", ">= 0 (0: use contact.v_c)", c.slipperiness);
}

// [protocol]: seed, placement, compression, rest, decorrelation cycles, wall speed, strain.
void validate_protocol(Config& c) {
  if (c.seed < 0) bad("protocol.seed", ">= 0", std::to_string(c.seed));
  require(c.phi_init > 0 && c.phi_init <= 0.35, "protocol.phi_init", "in (0, 0.35] (random placement)", c.phi_init);
  require(c.compress_speed > 0, "protocol.compress_speed", "> 0 m/s", c.compress_speed);
  if (c.compress_model.empty()) c.compress_model = "same";  // as written by earlier versions
  if (c.compress_model != "same" && !contact::Laws::known(c.compress_model))
    bad("protocol.compress_model", "one of same, " + contact::Laws::names(), "'" + c.compress_model + "'");
  require(c.relax_time >= 0, "protocol.relax_time", ">= 0 s", c.relax_time);
  if (c.decorrelate_cycles < 0) bad("protocol.decorrelate_cycles", ">= 0", std::to_string(c.decorrelate_cycles));
  require(c.decorrelate_strain > 0, "protocol.decorrelate_strain", "> 0", c.decorrelate_strain);
  require(c.decorrelate_dilation > 0 && c.decorrelate_dilation < 1, "protocol.decorrelate_dilation", "in (0, 1)",
          c.decorrelate_dilation);
  require(c.wall_speed > 0, "protocol.wall_speed", "> 0 m/s", c.wall_speed);
  require(c.strain_target >= 0, "protocol.strain_target", ">= 0", c.strain_target);
}

// [integration]: dt (seconds or auto, with what auto needs), dt_prepare, dt_safety, dt_max.
void validate_integration(Config& c) {
  c.dt_auto = c.dt_text == "auto";
  if (c.dt_auto) {
    require(c.dt_prepare > 0, "integration.dt_prepare", "> 0 s when integration.dt = auto (the preparation keeps a fixed dt)",
            c.dt_prepare);
    c.dt = c.dt_prepare;
    require(c.sample_strain > 0, "output.sample_strain",
            "> 0 when integration.dt = auto (the shear stage is sampled at fixed strain)", c.sample_strain);
  } else {
    std::size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(c.dt_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != c.dt_text.size()) bad("integration.dt", "a time in s or auto", "'" + c.dt_text + "'");
    c.dt = v;
    require(c.dt > 0, "integration.dt", "> 0 s", c.dt);
    if (c.sample_strain != 0)
      bad("output.sample_strain", "0 unless integration.dt = auto (a fixed dt samples every output.sample_every steps)",
          num(c.sample_strain));
  }
  require(c.dt_prepare >= 0, "integration.dt_prepare", ">= 0 s (0: same as dt)", c.dt_prepare);
  if (c.dt_prepare == 0) c.dt_prepare = c.dt;
  require(c.dt_safety > 0 && c.dt_safety < 1, "integration.dt_safety", "in (0, 1)", c.dt_safety);
  require(c.dt_max >= 0, "integration.dt_max", ">= 0 s (0: the single-contact limit at the overlap bound)", c.dt_max);
  require(c.sample_strain >= 0, "output.sample_strain", ">= 0", c.sample_strain);
}

// [neighbour], [limits], [output] (no output over another or over the start file), [run],
// [start] and scene.phi_convention.
void validate_event_windows(Config& c) {
  if (c.event_snapshot_every < 0)
    bad("output.event_snapshot_every", ">= 0 steps", std::to_string(c.event_snapshot_every));
  require(c.event_window_before >= 0, "output.event_window_before", ">= 0", c.event_window_before);
  require(c.event_window_after >= 0, "output.event_window_after", ">= 0", c.event_window_after);
  require(c.trigger_dt_q > 0, "trigger.dt_q", "> 0", c.trigger_dt_q);
  require(c.trigger_threshold > 0, "trigger.threshold", "> 0", c.trigger_threshold);
  require(c.trigger_merge_gap >= 0, "trigger.merge_gap", ">= 0", c.trigger_merge_gap);
  if (c.trigger_history < 10 || c.trigger_history > 1000000)
    bad("trigger.history", "in [10, 1000000]", std::to_string(c.trigger_history));
  if (c.trigger_warmup < 10 || c.trigger_warmup > c.trigger_history)
    bad("trigger.warmup", "in [10, trigger.history = " + std::to_string(c.trigger_history) + "]",
        std::to_string(c.trigger_warmup));
  if (c.event_snapshot_every > 0 && c.sample_every == 0 && !c.dt_auto)
    bad("output.event_snapshot_every", "0 when output.sample_every = 0 (the trigger reads the shear samples)",
        std::to_string(c.event_snapshot_every));
}

void validate_outputs_and_run(Config& c) {
  require(c.skin > 0, "neighbour.skin", "> 0 m", c.skin);
  require(c.max_overlap_ratio > 0 && c.max_overlap_ratio < 1, "limits.max_overlap_ratio", "in (0, 1)", c.max_overlap_ratio);
  if (c.monitor_every < 1) bad("limits.monitor_every", ">= 1 steps", std::to_string(c.monitor_every));
  if (c.sample_every < 0) bad("output.sample_every", ">= 0 steps", std::to_string(c.sample_every));
  if (c.snapshot_every < 0) bad("output.snapshot_every", ">= 0 steps", std::to_string(c.snapshot_every));
  if (c.checkpoint_every < 0) bad("output.checkpoint_every", ">= 0 steps", std::to_string(c.checkpoint_every));
  require(c.progress_seconds >= 0, "output.progress_seconds", ">= 0 s", c.progress_seconds);
  if (c.output.empty()) bad("output.file", "a path", "''");
  if (c.checkpoint.empty()) c.checkpoint = c.output + ".ckpt.h5";
  // Outputs that are the same file as another output or as the input would overwrite it.
  auto same_file = [](const std::string& a, const std::string& b) {
    std::error_code ec;
    return std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec);
  };
  if (same_file(c.checkpoint, c.output))
    bad("output.checkpoint", "another file than output.file", "'" + c.checkpoint + "', which is output.file");
  if (!c.start_file.empty() && same_file(c.output, c.start_file))
    bad("output.file", "another file than start.file", "'" + c.output + "', which is start.file");
  if (!c.start_file.empty() && same_file(c.checkpoint, c.start_file))
    bad("output.checkpoint", "another file than start.file", "'" + c.checkpoint + "', which is start.file");
  if (c.threads < 1 || c.threads > 32) bad("run.threads", "1 to 32", std::to_string(c.threads));
  if (!(c.spin_us >= 0) || !std::isfinite(c.spin_us)) bad("run.spin_us", ">= 0 us", num(c.spin_us));
  if (c.start_format != "lammps" && c.start_format != "extxyz" && c.start_format != "checkpoint")
    bad("start.format", "lammps, extxyz or checkpoint", "'" + c.start_format + "'");
  if (c.start_units != "si" && c.start_units != "cgs") bad("start.units", "si or cgs", "'" + c.start_units + "'");
  if (c.phi_convention != "paper" && c.phi_convention != "mobile")
    bad("scene.phi_convention", "paper or mobile", "'" + c.phi_convention + "'");
}

// A generated scene's Z0 from phi in its convention, both phi conventions, the shear rate, and
// the refusals that need them (Z0 too small, phi_init not below phi_mobile, step counts past
// 4.6e18).
void derive_generated_geometry(Config& c) {
  const double area = c.box_x * c.box_y;
  const double v_mobile = mobile_volume(c);
  const double v_wall = wall_volume_inside(c);
  c.z0 = c.phi_convention == "paper" ? (v_mobile + v_wall) / (area * c.phi) : v_mobile / (area * c.phi);
  const double z_min = 2.0 * c.d;  // room for at least one large sphere between the wall planes
  if (c.z0 < z_min)
    bad("scene.phi", "small enough that Z0 >= 2 d = " + num(z_min) + " m", num(c.phi) + ", which gives Z0 = " + num(c.z0) + " m");
  c.phi_mobile = v_mobile / (area * c.z0);
  c.phi_paper = (v_mobile + v_wall) / (area * c.z0);
  // The placement box (Z0 phi_mobile / phi_init) must be taller than Z0, or "compression"
  // would pull the top wall outward.
  if (!(c.phi_init < c.phi_mobile))
    bad("protocol.phi_init", "below the mobile spheres' packing fraction at Z0 (" + num(c.phi_mobile) +
        " for scene.phi = " + num(c.phi) + ")", num(c.phi_init));
  c.shear_rate = c.wall_speed / c.z0;
  // A stage longer than 2^62 steps cannot be counted (and would never end): refuse it.
  const double shear_steps = c.strain_target * c.z0 / (c.wall_speed * c.dt);
  if (!c.dt_auto && !(shear_steps < 4.6e18))
    bad("integration.dt", "large enough for the shear stage to have fewer than 4.6e18 steps",
        num(c.dt) + " s, which gives " + num(shear_steps) + " steps");
  const double relax_steps = c.relax_time / c.dt_prepare;
  if (!(relax_steps < 4.6e18))
    bad("integration.dt_prepare", "large enough for protocol.relax_time to be fewer than 4.6e18 steps",
        num(c.dt_prepare) + " s, which gives " + num(relax_steps) + " steps");
}

}  // namespace

void validate(Config& c) {
  validate_scene_and_contact(c);
  validate_protocol(c);
  validate_integration(c);
  validate_outputs_and_run(c);
  validate_event_windows(c);
  if (c.start_file.empty()) {  // a start file's Z0 and Vc come with the scene (scene_from_file)
    derive_generated_geometry(c);
    derive_v_c(c);
  }
}

void derive_v_c(Config& c) {
  if (!contact::Laws::uses_v_c(c.contact.model) && !contact::Laws::uses_v_c(c.compress_model)) return;
  if (c.slipperiness > 0) c.contact.v_c = c.d * c.shear_rate / std::pow(c.slipperiness, 1.0 / c.contact.alpha);
  const std::string range = "> 0 m/s for the " + c.contact.model + " model (or set contact.slipperiness > 0)";
  require(c.contact.v_c > 0, "contact.v_c", range.c_str(), c.contact.v_c);
}

std::vector<formats::Parameter> parameter_list(const Config& c_in) {
  Config c = c_in;
  auto table = option_table(c);
  std::vector<formats::Parameter> out;
  for (auto& o : table) {
    const std::string name = o.name;
    const auto dot = name.find('.');
    out.push_back({name.substr(0, dot), name.substr(dot + 1), to_text(o.target), o.unit});
  }
  out.push_back({formats::kParamDerivedSection, formats::kParamZ0, exact(c.z0), "m"});
  out.push_back({"derived", "shear_rate", exact(c.shear_rate), "1/s"});
  out.push_back({"derived", "v_c", exact(c.contact.v_c), "m/s"});
  out.push_back({"derived", "phi", exact(c.phi_paper), "1"});
  out.push_back({"derived", "phi_mobile", exact(c.phi_mobile), "1"});
  out.push_back({"derived", "z0_over_d", exact(c.z0 / c.d), "1"});
  return out;
}

}  // namespace sim
