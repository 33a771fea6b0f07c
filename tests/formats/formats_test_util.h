// tests/formats/formats_test_util.h -- what the record and checkpoint tests share: a scratch
// folder per test and the check that a call throws a FormatError naming what it should.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "formats/record.h"  // FormatError
#include "tests/temp_dir.h"

namespace formatstest {

// <tmp>/formats-<suite>-<test>-<pid>
struct TempDir : testsupport::TempDir {
  TempDir() : testsupport::TempDir("formats-") {}
};

template <class F>
void expect_format_error(F&& f, std::initializer_list<const char*> fragments) {
  try {
    f();
    ADD_FAILURE() << "expected FormatError";
  } catch (const formats::FormatError& e) {
    const std::string msg = e.what();
    for (const char* frag : fragments) EXPECT_NE(msg.find(frag), std::string::npos) << "'" << frag << "' not in: " << msg;
  }
}

}  // namespace formatstest
