// tests/simulator/expect_error.h -- a call that must throw, with a message naming what it should.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

// Runs f, which must throw E with a message containing each of parts; if f returns instead,
// the test fails with the message `unless` (fatally, but FAIL() returns from this helper only).
template <class E, class F>
void expect_error(F&& f, std::initializer_list<const char*> parts, const std::string& unless) {
  try {
    f();
    FAIL() << unless;
  } catch (const E& e) {
    const std::string m = e.what();
    for (const char* part : parts) EXPECT_NE(m.find(part), std::string::npos) << m;
  }
}
