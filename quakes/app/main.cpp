// quakes -- command-line entry: parse, analyse, write. Exit codes: 0 done, 2 bad arguments
// or parameters, 3 file or format error (missing, truncated, wrong schema, missing dataset,
// cannot write), 4 data error (NaN in a series, series too short for the interval, no shear
// stage), 1 anything else. Every failure is one line on stderr.
#include <cstdio>
#include <exception>
#include <string>

#include "formats/record.h"
#include "quakes/analysis/errors.h"
#include "quakes/app/commands.h"
#include "quakes/app/options.h"

namespace {

// Messages are one line: a newline inside (from a library) would break log parsing.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const quakes::Options o = quakes::parse_command_line(argc, argv);
    if (o.help) {
      std::printf("%s\n", o.help_text.c_str());
      return 0;
    }
    quakes::run_command(o);
    return 0;
  } catch (const quakes::InputError& e) {
    std::fprintf(stderr, "quakes: %s\n", one_line(e.what()).c_str());
    return 2;
  } catch (const formats::FormatError& e) {
    std::fprintf(stderr, "quakes: file error: %s\n", one_line(e.what()).c_str());
    return 3;
  } catch (const quakes::DataError& e) {
    std::fprintf(stderr, "quakes: data error: %s\n", one_line(e.what()).c_str());
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quakes: %s\n", one_line(e.what()).c_str());
    return 1;
  }
}
