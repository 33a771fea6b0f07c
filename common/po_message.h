// common/po_message.h -- a Boost.Program_options error's message, built without hanging.
//
// Boost.Program_options (1.74) builds a message by replacing each %placeholder% of its template
// for as long as one is found, so a substituted text that holds a placeholder itself (a value
// "%value%", an unknown option "--x%canonical_option%") never stops growing: shearsim and quakes
// hung on such input (found by fuzz/fuzz_ini). The copy here stands a private character in for
// '%' in what is substituted, and puts '%' back into the finished message.
#pragma once

#include <boost/program_options/errors.hpp>

#include <algorithm>
#include <exception>
#include <string>

namespace common {

struct DefusedPoError : boost::program_options::error_with_option_name {
  static constexpr char kStandIn = '\x1f';
  explicit DefusedPoError(const boost::program_options::error_with_option_name& e)
      : boost::program_options::error_with_option_name(e) {
    for (auto& entry : m_substitutions) std::replace(entry.second.begin(), entry.second.end(), '%', kStandIn);
  }
  std::string message() const {
    std::string m = what();
    std::replace(m.begin(), m.end(), kStandIn, '%');
    return m;
  }
};

// e.what(), or for an error that names an option, its message built the safe way.
inline std::string po_message(const std::exception& e) {
  if (const auto* named = dynamic_cast<const boost::program_options::error_with_option_name*>(&e))
    return DefusedPoError(*named).message();
  return e.what();
}

}  // namespace common
